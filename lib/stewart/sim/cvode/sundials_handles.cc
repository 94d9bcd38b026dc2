#include "stewart/sim/cvode/sundials_handles.h"

#include <cstdlib>

namespace stewart::cvode {

std::string FlagName(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string result = name != nullptr ? name : "UNKNOWN";
  std::free(name);
  return result;
}

}  // namespace stewart::cvode
