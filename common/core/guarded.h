#pragma once
// Runs a handler so that nothing it throws leaves it: an exception is
// counted in `exceptions`, logged with `what` (the handler's name), and
// swallowed. Every bus callback and worker task of a node runs through it,
// so one bad sample never takes a process down.

#include <atomic>
#include <exception>
#include <string_view>

#include <spdlog/spdlog.h>

namespace actformer {

template <class F>
void guarded(std::string_view what, std::atomic<uint64_t>& exceptions, F&& handler) noexcept {
  try {
    handler();
  } catch (const std::exception& e) {
    ++exceptions;
    spdlog::error("{}: handler threw: {}", what, e.what());
  } catch (...) {
    ++exceptions;
    spdlog::error("{}: handler threw a non-standard exception", what);
  }
}

}  // namespace actformer
