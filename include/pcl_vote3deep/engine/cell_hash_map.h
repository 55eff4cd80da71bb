// CellHashMap: an open-addressing hash map from packed 64-bit cell keys to row indices, the
// coordinate index of SparseFeatureGrid.  Linear probing, power-of-two capacity, load <= 0.5.
#pragma once

#include <cstdint>
#include <vector>

namespace pcl_vote3deep {

class CellHashMap {
 public:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t(0);

  CellHashMap() = default;

  std::size_t size() const { return size_; }
  void clear() {
    keys_.assign(keys_.size(), kEmpty);
    size_ = 0;
  }
  /// Makes room for n entries without rehashing.
  void reserve(std::size_t n) {
    std::size_t cap = 16;
    while (cap < 2 * n) cap <<= 1;
    if (cap > keys_.size()) rehash(cap);
  }

  /// Value for key, or -1.
  std::int64_t find(std::uint64_t key) const {
    if (keys_.empty()) return -1;
    std::size_t m = keys_.size() - 1;
    for (std::size_t i = hash(key) & m;; i = (i + 1) & m) {
      const std::uint64_t k = keys_[i];
      if (k == key) return vals_[i];
      if (k == kEmpty) return -1;
    }
  }

  /// Inserts key -> value if the key is absent; returns the value stored for key afterwards
  /// (the existing one if it was present).
  std::int64_t insert(std::uint64_t key, std::int64_t value) {
    if (2 * (size_ + 1) > keys_.size()) rehash(keys_.empty() ? 16 : 2 * keys_.size());
    std::size_t m = keys_.size() - 1;
    for (std::size_t i = hash(key) & m;; i = (i + 1) & m) {
      const std::uint64_t k = keys_[i];
      if (k == key) return vals_[i];
      if (k == kEmpty) {
        keys_[i] = key;
        vals_[i] = value;
        ++size_;
        return value;
      }
    }
  }

  static std::size_t hash(std::uint64_t k) {
    // splitmix64 finaliser: spreads neighbouring cells across the table.
    k ^= k >> 30;
    k *= 0xbf58476d1ce4e5b9ULL;
    k ^= k >> 27;
    k *= 0x94d049bb133111ebULL;
    k ^= k >> 31;
    return static_cast<std::size_t>(k);
  }

 private:
  void rehash(std::size_t cap) {
    std::vector<std::uint64_t> old_k;
    std::vector<std::int64_t> old_v;
    old_k.swap(keys_);
    old_v.swap(vals_);
    keys_.assign(cap, kEmpty);
    vals_.assign(cap, -1);
    size_ = 0;
    for (std::size_t i = 0; i < old_k.size(); ++i)
      if (old_k[i] != kEmpty) insert(old_k[i], old_v[i]);
  }

  std::vector<std::uint64_t> keys_;
  std::vector<std::int64_t> vals_;
  std::size_t size_ = 0;
};

}  // namespace pcl_vote3deep
