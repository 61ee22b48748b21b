// Counts global operator new calls in test binaries (linked into every *_tests binary).
//   AllocCounter c;  loop();  REQUIRE(c.count() == 0);
#pragma once

#include <atomic>
#include <cstddef>

namespace rcbench::testing {

std::size_t AllocationsSoFar() noexcept;

class AllocCounter {
 public:
  AllocCounter() : start_(AllocationsSoFar()) {}
  std::size_t count() const noexcept { return AllocationsSoFar() - start_; }

 private:
  std::size_t start_;
};

}  // namespace rcbench::testing
