// src/arch/kernels.cpp - one backend's entry of the registry (src/backend.hpp): its batch
// kernels, instantiated here from src/kernels.hpp on the backend's lanes, and the parts
// the other families define for it (src/robot/sweep_kernels.cpp,
// src/trajectory/kernels.cpp). CMake compiles this file once per backend of the platform
// (cmake/TframeBackends.cmake), with -DTFRAME_ARCH_ISA=<name> and the backend's flags;
// the kernels are in an anonymous namespace, so no code for this backend leaks into a
// symbol another translation unit could link to.
#include "src/backend.hpp"
#include "src/kernels.hpp"
#include "src/per_isa.hpp"

namespace tframe::detail {
namespace {

template <class T>
Backend<T> make_backend() {
    static_assert(Lanes<T>::width * sizeof(T) <= kMaxRegisterBytes,
                  "a register wider than TFRAME_MAX_REGISTER_BYTES (cmake/TframeBackends.cmake)");
    return {kIsa, Lanes<T>::width, Kernels<T, Lanes<T>>::table(kIsa), sweep_kernel<T, kIsa>(),
            sweep_poses_kernel<T, kIsa>(), jacobian_kernel<T, kIsa>(), &traj::traj_kernels_for<T, kIsa>()};
}

}  // namespace

template <>
const Backend<float>& backend_entry<float, kIsa>() {
    static const Backend<float> entry = make_backend<float>();
    return entry;
}

template <>
const Backend<double>& backend_entry<double, kIsa>() {
    static const Backend<double> entry = make_backend<double>();
    return entry;
}

}  // namespace tframe::detail
