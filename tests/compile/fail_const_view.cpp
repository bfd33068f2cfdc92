// Must NOT compile: a read-only view (PointsView<const T>, what a const container or
// read-only memory gives) cannot be written; tests/CMakeLists.txt expects the
// compiler to name the deleted assignment.
#include <tframe/batch.hpp>

int main() {
    using namespace tframe;
    const Points<float> pts(4);
    PointsView<const float> view(pts);
    view = pts >> Frame<float>();
}
