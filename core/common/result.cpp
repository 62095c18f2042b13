#include "core/common/result.hpp"

namespace haptoscope {

Error make_error(const std::string& file, const std::string& where, const std::string& what) {
  std::string message;
  for (const std::string* part : {&file, &where, &what}) {
    if (part->empty()) continue;
    if (!message.empty()) message += ": ";
    message += *part;
  }
  return Error{message};
}

}  // namespace haptoscope
