// Refers to the link-time tag that headers pinning EIGEN_MAX_ALIGN_BYTES=32 would name
// (tframe/abi.hpp): linking it with this libtframe must fail (CMakeLists.txt).
namespace tframe::detail::abi {
extern const char eigen_max_align_bytes_32_static_32;
}

int main() { return tframe::detail::abi::eigen_max_align_bytes_32_static_32; }
