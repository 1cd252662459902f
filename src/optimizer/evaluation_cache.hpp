#pragma once
// A cache of evaluation results keyed by genome, shared by the threads that evaluate a batch:
// a genome already evaluated (NSGA-II often breeds clones) is not simulated again.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include <tbb/concurrent_hash_map.h>

#include "core/rng.hpp"

namespace tres::optimizer {

// Gene: the element type of a genome (double, int, ...). Keys compare gene by gene with ==, so
// a genome containing NaN never matches (not even itself). Value: any copyable type.
template <class Gene, class Value>
class EvaluationCache {
 public:
  using Key = std::vector<Gene>;

  // The cached value, if any (counts a hit or a miss).
  std::optional<Value> find(const Key& key) const {
    typename Map::const_accessor slot;
    if (map_.find(slot, key) && slot->second) {
      hits_.fetch_add(1, std::memory_order_relaxed);
      return *slot->second;
    }
    misses_.fetch_add(1, std::memory_order_relaxed);
    return std::nullopt;
  }

  // Stores `value` unless the key is already there; returns whether it was stored. Does not
  // count as a lookup.
  bool insert(const Key& key, Value value) {
    typename Map::accessor slot;
    if (!map_.insert(slot, key) && slot->second) return false;
    slot->second = std::move(value);
    return true;
  }

  // The cached value, or compute(key) stored and returned (a miss). Threads asking for the same
  // key at once wait for one computation instead of repeating it; other keys are not blocked.
  // If compute throws, nothing is stored and the exception propagates.
  template <class Compute>
  Value get_or_compute(const Key& key, Compute&& compute) {
    typename Map::accessor slot;  // holds this key's lock until we return
    if (!map_.insert(slot, key) && slot->second) {
      hits_.fetch_add(1, std::memory_order_relaxed);
      return *slot->second;
    }
    misses_.fetch_add(1, std::memory_order_relaxed);
    try {
      slot->second = std::invoke(std::forward<Compute>(compute), key);
    } catch (...) {
      map_.erase(slot);
      throw;
    }
    return *slot->second;
  }

  std::size_t size() const { return map_.size(); }
  std::uint64_t hits() const { return hits_.load(std::memory_order_relaxed); }
  std::uint64_t misses() const { return misses_.load(std::memory_order_relaxed); }

  // Not safe while other threads use the cache.
  void clear() {
    map_.clear();
    hits_ = 0;
    misses_ = 0;
  }

 private:
  struct KeyHashCompare {
    static std::size_t hash(const Key& key) {
      std::uint64_t h = key.size();
      for (const Gene& gene : key) h = core::mix64(h ^ std::hash<Gene>{}(gene));
      return static_cast<std::size_t>(h);
    }
    static bool equal(const Key& a, const Key& b) { return a == b; }
  };
  // An empty optional marks a slot whose value is being computed (never visible to readers,
  // who wait on the slot's lock).
  using Map = tbb::concurrent_hash_map<Key, std::optional<Value>, KeyHashCompare>;

  Map map_;
  mutable std::atomic<std::uint64_t> hits_{0};
  mutable std::atomic<std::uint64_t> misses_{0};
};

}  // namespace tres::optimizer
