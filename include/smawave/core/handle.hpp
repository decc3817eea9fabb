#pragma once
// A move-only owner of one C library handle with its destroy function (SUNDIALS memory, vectors,
// matrices, linear solvers): the handle is destroyed exactly once, when the owner goes.
#include <utility>

namespace smawave {

template <class T, void (*Destroy)(T)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(T h) : h_(h) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : h_(std::exchange(o.h_, nullptr)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) { reset(); h_ = std::exchange(o.h_, nullptr); }
    return *this;
  }
  ~Handle() { reset(); }
  T get() const noexcept { return h_; }
  explicit operator bool() const noexcept { return h_ != nullptr; }

 private:
  void reset() noexcept {
    if (h_) Destroy(h_);
    h_ = nullptr;
  }
  T h_ = nullptr;
};

}  // namespace smawave
