// Must compile: the chains that make sense (the counterpart of fail_*.cpp).
#include <tframe/checked.hpp>

TFRAME_FRAME_TAG(World);
TFRAME_FRAME_TAG(Base);
TFRAME_FRAME_TAG(Tool);

int main() {
    using namespace tframe;
    const Typed<Frame<double>, Tool, Base> tb{Frame<double>()};
    const Typed<Frame<double>, Base, World> bw{Frame<double>()};
    const Typed<Frame<double>, Tool, World> tw = tb >> bw;
    const Typed<Frame<double>, Base, Tool> bt = !tb;
    const Typed<Frame<double>, Tool, Base> again = tw << bw;
    const Typed<Vec3<double>, Tool> p{Vec3<double>::Zero()};
    const Typed<Vec3<double>, World> pw = p >> tb >> bw;
    const Typed<Vec3<double>, Tool> pt = pw << bw << tb;
    (void)bt, (void)again, (void)pt;
    return 0;
}
