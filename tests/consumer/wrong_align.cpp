// Compiled with -DEIGEN_MAX_ALIGN_BYTES=64 and without tframe's definitions: must not
// compile (CMakeLists.txt).
#include <tframe/frame.hpp>

int main() { return int(tframe::Frame<double>().pos().x()); }
