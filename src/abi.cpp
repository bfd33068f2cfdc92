// The link-time tag of include/tframe/abi.hpp: defined under the name that spells the
// Eigen settings this library is compiled with, so a file compiled with others (or
// against headers of another build) fails to link, naming what it expected.
#include "tframe/abi.hpp"

namespace tframe::detail::abi {
extern const char TFRAME_DETAIL_ABI_TAG = 0;
}  // namespace tframe::detail::abi
