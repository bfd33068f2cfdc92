// Must NOT compile: a frame typed with one tag (a forgotten parent) is not a point.
#include <tframe/checked.hpp>

TFRAME_FRAME_TAG(Tool);

int main() {
    const tframe::Typed<tframe::Frame<double>, Tool> bad{tframe::Frame<double>()};
    (void)bad;
}
