#pragma once
/// \file
/// Typed 32-bit index handles for vertices, halfedges, edges and faces.

#include <cstdint>
#include <functional>
#include <limits>

namespace delmesh {

/// A 32-bit index tagged with the element kind, so that a Vertex cannot be
/// compared with or passed as a Face. The default handle is invalid.
template <class Tag>
class Handle {
public:
  using Index = std::uint32_t;
  static constexpr Index invalid_index = std::numeric_limits<Index>::max();

  constexpr Handle() = default;
  constexpr explicit Handle(Index idx) : idx_(idx) {}

  /// The raw index; meaningful only when is_valid().
  [[nodiscard]] constexpr Index idx() const { return idx_; }
  [[nodiscard]] constexpr bool is_valid() const { return idx_ != invalid_index; }

  constexpr bool operator==(const Handle&) const = default;
  constexpr auto operator<=>(const Handle&) const = default;

private:
  Index idx_ = invalid_index;
};

struct VertexTag {};
struct HalfedgeTag {};
struct EdgeTag {};
struct FaceTag {};

using Vertex = Handle<VertexTag>;
using Halfedge = Handle<HalfedgeTag>;
using Edge = Handle<EdgeTag>;
using Face = Handle<FaceTag>;

}  // namespace delmesh

template <class Tag>
struct std::hash<delmesh::Handle<Tag>> {
  std::size_t operator()(delmesh::Handle<Tag> h) const noexcept { return h.idx(); }
};
