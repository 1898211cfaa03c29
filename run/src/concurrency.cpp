#include "rlnav/run/concurrency.h"

#include <stdexcept>
#include <string>

namespace rlnav {

ExclusiveUse::Scope::Scope(ExclusiveUse* use, const char* what) : use_(use) {
  if (use_->busy_.exchange(true, std::memory_order_acquire)) {
    throw std::runtime_error(std::string(what) +
                             ": called while another thread is using this object; it is not "
                             "thread-safe: give each thread its own (docs/python.md, "
                             "\"Threads\")");
  }
}

}  // namespace rlnav
