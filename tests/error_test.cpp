// The error family (tframe/error.hpp, docs/errors.md): one root under
// std::runtime_error, one base per class, one message style, and each part of the
// library throwing its class.
#include "tframe/error.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "support/errors.hpp"
#include "tframe/checked.hpp"
#include "tframe/frame_graph.hpp"
#include "tframe/frame_tree.hpp"
#include "tframe/json_screen.hpp"
#include "tframe/ply.hpp"
#include "tframe/robot.hpp"
#include "tframe/serialize.hpp"
#include "tframe/trajectory.hpp"

namespace tframe::test {
namespace {

static_assert(std::is_base_of_v<std::runtime_error, Error>);
static_assert(std::is_base_of_v<Error, InputFileError> && std::is_base_of_v<Error, FormatError>);
static_assert(std::is_base_of_v<FormatError, ply::Error> && std::is_base_of_v<FormatError, ArchiveError> &&
              std::is_base_of_v<FormatError, JsonScreenError>);
static_assert(std::is_base_of_v<Error, FrameMismatch> && std::is_base_of_v<Error, TrajectoryError>);
static_assert(std::is_base_of_v<Error, FrameTreeError> && std::is_base_of_v<FrameTreeError, RobotError> &&
              std::is_base_of_v<FrameTreeError, FrameGraphError>);
// Not a logic_error or invalid_argument as well: a second std::exception base would make
// catch (const std::exception&) miss it.
static_assert(!std::is_base_of_v<std::logic_error, FrameMismatch>);
static_assert(!std::is_base_of_v<std::invalid_argument, TrajectoryError>);

TEST(Errors, OneMessageStyle) {
    EXPECT_STREQ(Error("rig.json: no frame 'x'").what(), "tframe: rig.json: no frame 'x'");
    EXPECT_STREQ(Error("tframe: already prefixed").what(), "tframe: already prefixed");
    EXPECT_STREQ(TrajectoryError("tframe::Trajectory: 1 pose").what(), "tframe: Trajectory: 1 pose");
    EXPECT_STREQ(Error("tframe.Frame: pos").what(), "tframe: Frame: pos");
    EXPECT_STREQ(Error("").what(), "tframe: ");
    EXPECT_STREQ(Error("rig.json: x").message(), "rig.json: x");
    const std::runtime_error plain("no prefix");
    EXPECT_STREQ(detail::message_of(plain), "no prefix");
    EXPECT_STREQ(detail::message_of(FormatError("a: b")), "a: b");
}

TEST(Errors, EveryClassIsCaughtAsTheRootAndAsAStandardException) {
    const auto caught = [](auto&& throwing) {
        int n = 0;
        try {
            throwing();
        } catch (const Error&) {
            ++n;
        }
        try {
            throwing();
        } catch (const std::exception& e) {
            n += std::string(e.what()).rfind("tframe: ", 0) == 0;
        }
        return n;
    };
    EXPECT_EQ(caught([] { throw InputFileError("f: cannot open"); }), 2);
    EXPECT_EQ(caught([] { throw ply::Error("f.ply: line 2: bad"); }), 2);
    EXPECT_EQ(caught([] { throw JsonScreenError(3, "bad"); }), 2);
    EXPECT_EQ(caught([] { throw RobotError("r.urdf: bad"); }), 2);
    EXPECT_EQ(caught([] { throw FrameGraphError("g.json: bad"); }), 2);
}

TEST(Errors, EachPartOfTheLibraryThrowsItsClass) {
    const std::vector<double> times{0.0, 0.0};
    const std::vector<Frame<double>> poses(2);
    EXPECT_EQ(error_of<TrajectoryError>([&] { Trajectory<double> t(times, poses); }),
              "Trajectory: times are not increasing: time 1 = 0 follows 0");
    const Trajectory<double> t({0.0, 1.0}, poses);
    EXPECT_EQ(error_of<TrajectoryError>([&] { (void)t.at(2.0); }).find("outside the trajectory's time range [0, 1]") !=
                  std::string::npos,
              true);
    const std::string missing = (std::filesystem::temp_directory_path() / "tframe-no-such.tum").string();
    EXPECT_EQ(error_of<InputFileError>([&] { (void)Trajectory<double>::read_tum(missing); }),
              missing + ": cannot open the trajectory file");
    std::istringstream json("{");
    Frame<double> f;
    EXPECT_NE(error_of<ArchiveError>([&] { load_json(json, f); }), "no exception");
    FrameTree<double> tree;
    EXPECT_EQ(error_of<FrameTreeError>([&] { (void)tree.resolve("a", "b"); }), "no frame 'a' in the frame tree");
    const Named<Frame<double>> a(Frame<double>(), "a", "b");
    EXPECT_EQ(error_of<FrameMismatch>([&] { (void)(a >> a); }), "cannot compose χ_{a,(b)} >> χ_{a,(b)}: 'b' is not 'a'");
    EXPECT_EQ(error_of<RobotError>([&] { (void)parse_urdf_description("<robot", "r.urdf"); }).rfind("r.urdf: ", 0), 0u);
}

}  // namespace
}  // namespace tframe::test
