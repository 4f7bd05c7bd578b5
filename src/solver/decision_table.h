// DecisionTable: open-addressing hash table from an element pair to an oracle decision, read
// concurrently by the descent and written only between rounds (serially).
#pragma once

#include <cstdint>
#include <vector>

#include "core/random.h"
#include "oracle/oracle.h"

namespace radmesh {

/// Maps a 64-bit pair key (receiver << 32 | source) to a Refinement, or to "pending" (asked
/// for, not yet evaluated). Linear probing in a power-of-two table kept at most half full.
/// find() is safe from many threads while nobody calls an insert/assign/clear.
class DecisionTable {
 public:
  /// What find() returns for a pair nobody asked about yet.
  static constexpr std::uint8_t kAbsent = 0xFF;
  /// A pair asked for in this round, evaluated before the next.
  static constexpr std::uint8_t kPending = 0xFE;

  DecisionTable() { clear(); }

  /// Forgets every entry (keeps the capacity).
  void clear() {
    if (keys_.empty()) resize(1 << 12);
    std::fill(keys_.begin(), keys_.end(), kEmptyKey);
    size_ = 0;
  }

  /// Decision for a pair: a Refinement value, kPending or kAbsent. O(1) expected.
  std::uint8_t find(std::uint64_t key) const {
    for (std::size_t i = slot(key);; i = (i + 1) & mask_) {
      if (keys_[i] == key) return values_[i];
      if (keys_[i] == kEmptyKey) return kAbsent;
    }
  }

  /// Marks a pair pending; returns false if it was already present (pending or decided).
  bool insertPending(std::uint64_t key) {
    if (2 * (size_ + 1) > keys_.size()) resize(2 * keys_.size());
    std::size_t i = slot(key);
    for (; keys_[i] != kEmptyKey; i = (i + 1) & mask_)
      if (keys_[i] == key) return false;
    keys_[i] = key;
    values_[i] = kPending;
    ++size_;
    return true;
  }

  /// Records the decision of a pair inserted before.
  void assign(std::uint64_t key, Refinement decision) {
    for (std::size_t i = slot(key);; i = (i + 1) & mask_)
      if (keys_[i] == key) {
        values_[i] = static_cast<std::uint8_t>(decision);
        return;
      }
  }

  std::size_t size() const { return size_; }

 private:
  // No element pair has both ids at the maximum (kNoElement), so this key is free.
  static constexpr std::uint64_t kEmptyKey = ~std::uint64_t{0};

  std::size_t slot(std::uint64_t key) const { return static_cast<std::size_t>(mix64(key)) & mask_; }

  void resize(std::size_t capacity) {
    std::vector<std::uint64_t> oldKeys = std::move(keys_);
    std::vector<std::uint8_t> oldValues = std::move(values_);
    keys_.assign(capacity, kEmptyKey);
    values_.assign(capacity, kAbsent);
    mask_ = capacity - 1;
    size_ = 0;
    for (std::size_t i = 0; i < oldKeys.size(); ++i) {
      if (oldKeys[i] == kEmptyKey) continue;
      std::size_t j = slot(oldKeys[i]);
      while (keys_[j] != kEmptyKey) j = (j + 1) & mask_;
      keys_[j] = oldKeys[i];
      values_[j] = oldValues[i];
      ++size_;
    }
  }

  std::vector<std::uint64_t> keys_;
  std::vector<std::uint8_t> values_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

}  // namespace radmesh
