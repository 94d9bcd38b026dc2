#include "stewart/common/user_error.h"

namespace stewart {

int ExitCodeFor(const std::exception& error) {
  return dynamic_cast<const UserError*>(&error) != nullptr ? kExitBadInput : kExitOther;
}

}  // namespace stewart
