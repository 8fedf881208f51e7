#pragma once
/// \file
/// Typed per-element data: a vector indexed by a handle type. Algorithms that
/// add elements (split) grow the attributes they own; see make_delaunay.

#include <cstddef>
#include <vector>

#include "delmesh/core/growth.h"
#include "delmesh/core/handles.h"

namespace delmesh {

/// Data of type T for every element of kind H, indexed by H.
template <class H, class T>
class ElementData {
public:
  ElementData() = default;
  explicit ElementData(std::size_t n, const T& value = T()) : data_(n, value) {}
  explicit ElementData(std::vector<T> values) : data_(std::move(values)) {}
  /// A copy has the source's capacity (the readers' room for refinement),
  /// so that its first append does not copy it again.
  ElementData(const ElementData& other) { *this = other; }
  ElementData& operator=(const ElementData& other) {
    if (this != &other) {
      std::vector<T> copy;
      copy.reserve(other.data_.capacity());
      copy.assign(other.data_.begin(), other.data_.end());
      data_ = std::move(copy);
    }
    return *this;
  }
  ElementData(ElementData&&) noexcept = default;
  ElementData& operator=(ElementData&&) noexcept = default;
  ~ElementData() = default;

  T& operator[](H h) { return data_[h.idx()]; }
  const T& operator[](H h) const { return data_[h.idx()]; }

  [[nodiscard]] std::size_t size() const { return data_.size(); }
  void resize(std::size_t n, const T& value = T()) { data_.resize(n, value); }
  void reserve(std::size_t n) { data_.reserve(n); }
  /// Appends a value for the element with index size(); returns its handle.
  /// Grows the storage by 1/8 at a time (see detail::reserve_more).
  H push_back(const T& value) {
    detail::reserve_more(data_);
    data_.push_back(value);
    return H(static_cast<typename H::Index>(data_.size() - 1));
  }

  std::vector<T>& raw() { return data_; }
  const std::vector<T>& raw() const { return data_; }

private:
  std::vector<T> data_;
};

template <class T>
using VertexData = ElementData<Vertex, T>;
template <class T>
using HalfedgeData = ElementData<Halfedge, T>;
template <class T>
using EdgeData = ElementData<Edge, T>;
template <class T>
using FaceData = ElementData<Face, T>;

}  // namespace delmesh
