#pragma once
// Helpers shared by every structure-of-arrays store. A store is a plain struct of std::vector
// fields exposing `visit_fields(v)`, which calls v(name, field) for each field; permutation,
// hashing and frame output are then written once here for all stores.
#include <cstdint>
#include <cstring>
#include <span>
#include <string_view>
#include <vector>

namespace rb {

/// Reorders v so that new v[k] = old v[new_to_old[k]].
template <class T>
void apply_permutation(std::vector<T>& v, std::span<const std::uint32_t> new_to_old,
                       std::vector<T>& scratch) {
  if (v.empty()) return;
  scratch.resize(v.size());
  for (std::size_t k = 0; k < new_to_old.size(); ++k) scratch[k] = v[new_to_old[k]];
  v.swap(scratch);
}

/// Applies one permutation to all fields of a store at once.
template <class Store>
void permute_store(Store& s, std::span<const std::uint32_t> new_to_old) {
  s.visit_fields([&](std::string_view, auto& field) {
    using Vec = std::remove_reference_t<decltype(field)>;
    Vec scratch;
    apply_permutation(field, new_to_old, scratch);
  });
}

/// 64-bit FNV-1a over raw bytes: the `state_hash` of summary.json. Bit-identical states give
/// identical hashes; any differing bit changes it with overwhelming probability.
class StateHasher {
 public:
  void add_bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < n; ++k) {
      h_ ^= p[k];
      h_ *= 1099511628211ull;
    }
  }
  template <class T>
  void add(std::span<const T> v) {
    add_bytes(v.data(), v.size_bytes());
  }
  template <class T>
  void add(const std::vector<T>& v) {
    add(std::span<const T>(v));
  }
  template <class T>
  void add_value(const T& v) {
    add_bytes(&v, sizeof(T));
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 1469598103934665603ull;
};

}  // namespace rb
