// Fixed-capacity table behind typed handles {uint32_t id}: id = generation << 16 | (slot+1).
// Zero is never valid; destroying a slot bumps its generation so old ids are detected.
#pragma once
#include <cstdint>
#include <memory_resource>
#include <optional>
#include <vector>

namespace roam::capi {

template <typename T>
class HandlePool {
 public:
  HandlePool(uint32_t capacity, std::pmr::memory_resource* memory) : slots_(memory) { slots_.resize(capacity); }

  uint32_t Capacity() const { return static_cast<uint32_t>(slots_.size()); }

  // Returns the new id, or 0 when every slot is taken.
  uint32_t Insert(T value) {
    for (uint32_t i = 0; i < slots_.size(); ++i) {
      Slot& s = slots_[i];
      if (s.value) continue;
      s.value.emplace(std::move(value));
      return (static_cast<uint32_t>(s.generation) << 16) | (i + 1);
    }
    return 0;
  }

  T* Get(uint32_t id) {
    const uint32_t index = (id & 0xFFFFu);
    if (index == 0 || index > slots_.size()) return nullptr;
    Slot& s = slots_[index - 1];
    if (!s.value || s.generation != (id >> 16)) return nullptr;
    return &*s.value;
  }

  template <typename F>
  void ForEach(F&& f) {
    for (Slot& s : slots_) {
      if (s.value) f(*s.value);
    }
  }

  bool Erase(uint32_t id) {
    if (Get(id) == nullptr) return false;
    Slot& s = slots_[(id & 0xFFFFu) - 1];
    s.value.reset();
    s.generation = static_cast<uint16_t>(s.generation + 1);
    return true;
  }

 private:
  struct Slot {
    std::optional<T> value;
    uint16_t generation = 1;  // starts at 1 so no valid id equals a bare slot number
  };
  std::pmr::vector<Slot> slots_;
};

}  // namespace roam::capi
