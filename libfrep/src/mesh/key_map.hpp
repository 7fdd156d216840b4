// SPDX-License-Identifier: MIT
// KeyMap: the mesh layer's open-addressing map from 64-bit keys (grid edges, cells, mesh
// edges) to 32-bit indices: no node per entry, so millions of lookups stay cheap. Private to
// the mesh layer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace frep::mesh::detail {

// Open-addressing map from 64-bit keys to indices. The all-ones key marks an empty slot and
// may not be stored.
class KeyMap {
 public:
  explicit KeyMap(std::size_t expected = 0) { reset(expected); }

  void reset(std::size_t expected) {
    std::size_t cap = 64;
    while (cap < 2 * expected) cap *= 2;
    keys_.assign(cap, kEmpty);
    values_.assign(cap, 0);
    mask_ = cap - 1;
    size_ = 0;
  }

  /// find() of a key not stored.
  static constexpr std::uint32_t kMissing = ~std::uint32_t(0);

  /// The index stored for `key`, or kMissing.
  std::uint32_t find(std::uint64_t key) const {
    for (std::size_t s = slot(key);; s = (s + 1) & mask_) {
      if (keys_[s] == key) return values_[s];
      if (keys_[s] == kEmpty) return kMissing;
    }
  }
  /// The index stored for `key`, storing `value` first when the key is new.
  std::uint32_t find_or_insert(std::uint64_t key, std::uint32_t value) {
    bool inserted = false;
    return find_or_insert(key, value, inserted);
  }
  /// The same, saying whether the key was new.
  std::uint32_t find_or_insert(std::uint64_t key, std::uint32_t value, bool& inserted) {
    if (2 * (size_ + 1) > keys_.size()) grow();
    std::size_t s = slot(key);
    while (keys_[s] != kEmpty) {
      if (keys_[s] == key) {
        inserted = false;
        return values_[s];
      }
      s = (s + 1) & mask_;
    }
    keys_[s] = key;
    values_[s] = value;
    ++size_;
    inserted = true;
    return value;
  }
  std::size_t size() const { return size_; }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t(0);

  std::size_t slot(std::uint64_t k) const {
    // A multiply-xorshift mix: neighbouring grid edges must not land in neighbouring slots.
    k ^= k >> 31;
    k *= 0x7fb5d329728ea185ULL;
    k ^= k >> 27;
    k *= 0x81dadef4bc2dd44dULL;
    k ^= k >> 33;
    return static_cast<std::size_t>(k) & mask_;
  }

  void grow() {
    std::vector<std::uint64_t> keys = std::move(keys_);
    std::vector<std::uint32_t> values = std::move(values_);
    keys_.assign(keys.size() * 2, kEmpty);
    values_.assign(keys.size() * 2, 0);
    mask_ = keys_.size() - 1;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (keys[i] == kEmpty) continue;
      std::size_t s = slot(keys[i]);
      while (keys_[s] != kEmpty) s = (s + 1) & mask_;
      keys_[s] = keys[i];
      values_[s] = values[i];
    }
  }

  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> values_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

}  // namespace frep::mesh::detail
