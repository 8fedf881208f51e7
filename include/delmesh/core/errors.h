#pragma once
/// \file
/// The exception hierarchy thrown at the library's API edge. Expected outcomes
/// (a run that does not converge, an edge that cannot be swapped) are values in
/// reports, never exceptions.

#include <stdexcept>
#include <string>

namespace delmesh {

/// Base of every exception the library throws on purpose.
class Error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// Malformed input data: a file that does not parse, an index out of range, a
/// non-finite coordinate, a face that is not a triangle. The message names the
/// file and the line (text formats) or element (binary formats).
class InputError : public Error {
public:
  using Error::Error;
};

/// A file that cannot be opened, read, written or renamed.
class IoError : public Error {
public:
  using Error::Error;
};

/// A face list that is not a manifold, consistently oriented triangle mesh: an
/// edge with three faces, a pinched vertex, a Moebius strip, a duplicate face.
/// The message names the offending face, edge or vertex by its input index.
class TopologyError : public InputError {
public:
  using InputError::InputError;
};

}  // namespace delmesh
