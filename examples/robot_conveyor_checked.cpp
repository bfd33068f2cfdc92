// The paper's §6 example written with checked frames, both ways (paper §5): run-time
// names (tframe::Named) and compile-time tags (tframe::Typed). The subscripts of every
// operand are checked to chain; a wrong chain is shown failing at the end.
#include <tframe/checked.hpp>
#include <tframe/tframe.hpp>

#include <cstdio>

#include "robot_model.hpp"

namespace {
TFRAME_FRAME_TAG(World);
TFRAME_FRAME_TAG(Base);
TFRAME_FRAME_TAG(Shoulder);
TFRAME_FRAME_TAG(Elbow);
TFRAME_FRAME_TAG(Wrist);
TFRAME_FRAME_TAG(Flange);
TFRAME_FRAME_TAG(Tool);
TFRAME_FRAME_TAG(Belt);
TFRAME_FRAME_TAG(Item);
}  // namespace

int main() {
    using namespace tframe;
    const RobotAndConveyor m;

    // Run time: every frame carries its child and parent names.
    const Named x10(m.x10, "base", "world"), x21(m.x21, "shoulder", "base"), x32(m.x32, "elbow", "shoulder"),
        x43(m.x43, "wrist", "elbow"), x54(m.x54, "flange", "wrist"), x65(m.x65, "tool", "flange"),
        x70(m.x70, "belt", "world"), x87(m.x87, "item", "belt");
    const auto named = x87 >> x70 >> !x10 >> !x21 >> !x32 >> !x43 >> !x54 >> !x65;
    std::printf("Named: chi_{%s,(%s)}, item position seen from the tool (%.4f, %.4f, %.4f)\n",
                std::string(named.child()).c_str(), std::string(named.parent()).c_str(), named.value().pos().x(),
                named.value().pos().y(), named.value().pos().z());

    // Compile time: the frames are types; a wrong chain does not compile.
    using F = MovingFrame<double>;
    const Typed<F, Base, World> t10(m.x10);
    const Typed<F, Shoulder, Base> t21(m.x21);
    const Typed<F, Elbow, Shoulder> t32(m.x32);
    const Typed<F, Wrist, Elbow> t43(m.x43);
    const Typed<F, Flange, Wrist> t54(m.x54);
    const Typed<F, Tool, Flange> t65(m.x65);
    const Typed<F, Belt, World> t70(m.x70);
    const Typed<F, Item, Belt> t87(m.x87);
    const Typed<F, Item, Tool> typed = t87 >> t70 >> !t10 >> !t21 >> !t32 >> !t43 >> !t54 >> !t65;
    std::printf("Typed: chi_{%s,(%s)}, the same frame: %s\n", Item::name, Tool::name,
                approx_equal(typed.value(), named.value(), 1e-12) ? "yes" : "NO");

    // A chain that does not connect: forgetting to invert the wrist.
    try {
        (void)(x87 >> x70 >> !x10 >> !x21 >> !x32 >> x43);
    } catch (const FrameMismatch& e) {
        std::printf("A broken chain is caught: %s\n", e.message());
    }
    return approx_equal(typed.value(), named.value(), 1e-12) ? 0 : 1;
}
