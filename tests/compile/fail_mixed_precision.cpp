// Must NOT compile: float points through a double frame (tests/CMakeLists.txt expects the
// static_assert's message, "the same scalar type", not the overload set's errors).
#include <tframe/batch.hpp>

int main() {
    tframe::Points<float> cloud(4);
    const tframe::Frame<double> f;
    (void)(cloud >> f);
}
