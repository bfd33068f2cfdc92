// Eigen first, under -mavx512f -mfma, without tframe's definitions: Eigen's alignment is then
// 64 and fixed before any tframe header is seen, so this must not compile (CMakeLists.txt).
#include <Eigen/Core>
#include <tframe/frame.hpp>

int main() { return int(tframe::Frame<double>().pos().x()); }
