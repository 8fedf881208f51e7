#pragma once
// Internal: the lens rule, where on a constraint subedge [p, q] a split goes
// (docs/design.md, "Preserving the geometry"). A pure function of the
// geometry around the subedge, in coordinates along it: the split point is at
// distance x from p, and an apex is (ax, ay), ay > 0, in its face's plane.
// The angle at the split point between the directions to p and to the apex
// has cot = (x - ax) / ay, so "this edge stays locally Delaunay after the
// split" is a bound on x.

#include <array>
#include <cmath>
#include <limits>

namespace delmesh::detail {

// sqrt(x^2 + y^2); std::hypot only where the plain form over- or underflows
// (docs/design.md, "Lens rule arithmetic").
inline double norm2(double x, double y) {
  const double r = std::sqrt(x * x + y * y);
  return (std::isfinite(r) && r > 1e-150) ? r : std::hypot(x, y);
}

// The power of two nearest len / 2 (within [len / (2 sqrt 2), len / sqrt 2]).
inline double shell_radius(double len) { return std::exp2(std::round(std::log2(0.5 * len))); }

// Fraction of a subedge's length that a split point keeps from its ends.
inline constexpr double kEndMargin = 1.0 / 128;

// A side of a face other than the subedge whose local Delaunay property the
// split may break (every interior side, and boundary sides in split mode),
// with the cot of the angle that faces it from across (0 for a boundary edge).
struct Neighbour {
  bool constraint = false;
  double cot_gamma = 0;
};

// One face of the subedge (or of a neighbour, in the neighbour's frame).
struct SideGeom {
  bool present = false;
  double ax = 0, ay = 0;
  Neighbour at_p, at_q;  // the face's sides at p and at q
};

// A callable reference (no allocation, no copy of the callee).
template <class Signature>
class FunctionRef;
template <class R, class... Args>
class FunctionRef<R(Args...)> {
 public:
  template <class F>
  FunctionRef(const F& f)  // NOLINT(google-explicit-constructor): a lambda converts
      : ctx_(&f), call_([](const void* c, Args... a) -> R {
          return (*static_cast<const F*>(c))(a...);
        }) {}
  R operator()(Args... a) const { return call_(ctx_, a...); }

 private:
  const void* ctx_;
  R (*call_)(const void*, Args...);
};

// The face across side `at_p ? [p, c] : [c, q]` of face `face` (0: the face of
// [p, q], 1: that of [q, p]) in that side's own frame (its corner at p or q at
// 0, its other end at its length), or one not present on the boundary. Asked
// only where the look-ahead needs it: it reads the mesh a ring further out.
using AcrossFace = FunctionRef<SideGeom(int face, bool at_p)>;

// A constraint subedge [p, q] to split, in its own unit (any: the choice is a
// fraction of len and does not depend on it).
struct LensProblem {
  double len = 1;
  std::array<SideGeom, 2> faces;  // the face of [p, q], the face of [q, p]
  // p (q) is an endpoint of the input segment, with the radius inside which
  // only shell points are used.
  bool p_end = false, q_end = false;
  double rp = 0, rq = 0;
  // A split that leaves a constraint neighbour not locally Delaunay is made
  // (else deferred: docs/design.md, "Forced splits last").
  bool may_force = true;
  // Boundary edges are constraints (BoundaryMode::split).
  bool boundary_constraint = true;
};

struct SplitChoice {
  enum class Kind {
    deferred,  // every candidate leaves a neighbour behind and !may_force
    lens,      // x by the lens rule
    shell,     // no candidate at all: the shell rule's point
  };
  Kind kind = Kind::deferred;
  double x = 0;           // distance from p
  bool on_shell = false;  // (lens) a shell point of an input endpoint
};

// The lens rule's split point: keeps both halves locally Delaunay against the
// apexes where any point of the allowed range does, and otherwise (or then,
// among those) costs the fewest later splits (one step of look-ahead).
SplitChoice choose_split_point(const LensProblem& problem, AcrossFace across);

// The shell rule (SplitRule::shell): a power-of-two shell of the input
// endpoint, or the midpoint of a subedge between two added vertices.
struct ShellChoice {
  double x;
  bool midpoint;
};
inline ShellChoice shell_rule_point(double len, bool p_end, bool q_end) {
  if (p_end) return {shell_radius(len), false};
  if (q_end) return {len - shell_radius(len), false};
  return {0.5 * len, true};
}

}  // namespace delmesh::detail
