// Training and template files (dsp/include/niw/dtw/training.hpp, template.hpp): the
// reference recovered from warped noisy copies (medoid and DBA), a threshold that takes
// every example and no rejected stretch, and template CSV round trips and refusals.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>

#include "niw/dtw/bank.hpp"
#include "niw/dtw/training.hpp"
#include "test_dtw_support.hpp"

using namespace niw::dtw;
using namespace niw::dtw::testing;

namespace {

float gesture(double u)   // a dip and a rise, 0..1
{
    return float(1.0 - 0.5 * std::exp(-std::pow((u - 0.3) / 0.1, 2)) + 0.7 * std::exp(-std::pow((u - 0.7) / 0.08, 2)));
}

// The gesture at a random tempo with a smooth random time warp, noise, still floor around.
Recording performance(std::mt19937& rng, std::size_t length, double noise, std::size_t pad = 10)
{
    std::normal_distribution<double> g(0, 1);
    const double a = 0.15 * g(rng);
    Recording r(pad, 1.0f);
    for (std::size_t i = 0; i < length; ++i) {
        const double u = double(i) / double(length - 1);
        const double w = u + a * std::sin(3.14159 * u) * u * (1 - u) * 4;
        r.push_back(gesture(std::clamp(w, 0.0, 1.0)) + float(noise * g(rng)));
    }
    r.insert(r.end(), pad, 1.0f);
    return r;
}

Recording clean(std::size_t length)
{
    Recording r;
    for (std::size_t i = 0; i < length; ++i) r.push_back(gesture(double(i) / double(length - 1)));
    return r;
}

}  // namespace

TEST(DtwTraining, DtwDistanceIsFullDtw)
{
    const std::vector<float> a = {1, 2, 3}, b = {1, 1, 2, 3, 3};
    EXPECT_EQ(dtw_distance(a, b, 1), 0.0);
    EXPECT_EQ(dtw_distance(std::vector<float>{0, 0}, std::vector<float>{1}, 1), 2.0);
    const auto p = dtw_path(a, b, 1);
    ASSERT_FALSE(p.empty());
    EXPECT_EQ(p.front(), std::make_pair(std::size_t{0}, std::size_t{0}));
    EXPECT_EQ(p.back(), std::make_pair(std::size_t{2}, std::size_t{4}));
}

TEST(DtwTraining, RecoversTheGestureFromWarpedNoisyCopies)
{
    std::mt19937 rng(12);
    std::vector<Recording> examples;
    for (int i = 0; i < 8; ++i) examples.push_back(performance(rng, 50 + rng() % 30, 0.03, 0));
    const Recording truth = clean(64);
    double mean_example = 0;
    for (const auto& e : examples) mean_example += dtw_distance(e, truth, 1) / double(examples.size());
    for (Reference ref : {Reference::medoid, Reference::dba}) {
        TrainingOptions o;
        o.name = "crouch";
        o.reference = ref;
        const auto r = train(examples, {}, o);
        const double d = dtw_distance(r.reference.values, truth, 1);
        EXPECT_LT(d, mean_example) << (ref == Reference::dba ? "dba" : "medoid");
        EXPECT_GT(r.reference.options.threshold, r.worst_example);
        EXPECT_EQ(r.reference.name, "crouch");
    }
}

TEST(DtwTraining, ThresholdTakesNewPerformancesAndRejectsOtherMovement)
{
    std::mt19937 rng(13);
    std::normal_distribution<float> g(0, 1);
    std::vector<Recording> examples, rejected;
    for (int i = 0; i < 8; ++i) examples.push_back(performance(rng, 50 + rng() % 30, 0.02));
    for (int i = 0; i < 4; ++i) {   // swaying and shifting weight: slow wander around 1
        Recording r;
        float v = 1;
        for (int j = 0; j < 400; ++j) r.push_back(v = 1 + 0.97f * (v - 1) + 0.02f * g(rng));
        rejected.push_back(r);
    }
    TrainingOptions o;
    o.reference = Reference::dba;
    o.match.max_stretch = 2;
    const auto r = train(examples, rejected, o);
    EXPECT_TRUE(r.separable);
    EXPECT_LT(r.reference.options.threshold, r.best_rejected);

    TemplateBank bank;
    bank.add(r.reference);
    // new performances, faster and slower, in a stream of swaying
    Recording stream;
    std::vector<std::int64_t> starts;
    for (int i = 0; i < 10; ++i) {
        float v = 1;
        for (int j = 0; j < 120; ++j) stream.push_back(v = 1 + 0.97f * (v - 1) + 0.02f * g(rng));
        starts.push_back(std::int64_t(stream.size()));
        const auto p = performance(rng, 45 + rng() % 40, 0.02, 0);
        stream.insert(stream.end(), p.begin(), p.end());
    }
    const auto m = run(bank, stream);
    int hits = 0;
    for (auto s : starts)
        for (const auto& mt : m) hits += std::abs(mt.start - s) <= 6;
    EXPECT_GE(hits, 9);
    EXPECT_LE(m.size(), 11u);
}

TEST(DtwTraining, TrainingRefusesTooFewExamples)
{
    EXPECT_THROW(train(std::vector<Recording>{{1, 2, 3}}, {}, {}), std::invalid_argument);
    EXPECT_THROW(train(std::vector<Recording>{{1, 2, 3}, {}}, {}, {}), std::invalid_argument);
}

TEST(DtwTemplateCsv, RoundTripsMonoAndMultichannel)
{
    Template t = make_template({0.25f, -1.5f, 3.14159274f, 1e-7f}, 0.8, 1, "crouch");
    t.options.max_stretch = 2;
    t.options.min_length = 3;
    t.options.max_length = 40;
    t.normalisation = Normalisation::body_weight;
    const Template u = parse_template_csv(format_template_csv(t));
    EXPECT_EQ(u.name, "crouch");
    EXPECT_EQ(u.values, t.values);
    EXPECT_EQ(u.channels, 1u);
    EXPECT_EQ(u.options.threshold, 0.8);
    EXPECT_EQ(u.options.max_stretch, 2);
    EXPECT_EQ(u.options.min_length, 3u);
    EXPECT_EQ(u.options.max_length, 40u);
    EXPECT_EQ(u.normalisation, Normalisation::body_weight);

    Template m = make_template({1, 2, 3, 4, 5, 6}, 2, 3, "jump");
    char name[] = "/tmp/niw-dtw-test-XXXXXX";  // unique: test runs side by side do not collide
    const int fd = mkstemp(name);
    ASSERT_GE(fd, 0);
    close(fd);
    const std::string path = name;
    save_template_csv(m, path);
    const Template v = load_template_csv(path);
    std::remove(path.c_str());
    EXPECT_EQ(v.channels, 3u);
    EXPECT_EQ(v.values, m.values);
    EXPECT_EQ(v.name, "jump");
}

TEST(DtwTemplateCsv, ReadsThePlainContractFormat)
{
    EXPECT_EQ(parse_template_csv("value\n1\n2.5\n-3\n").values, (std::vector<float>{1, 2.5f, -3}));
    EXPECT_EQ(parse_template_csv("1\n2\n\n3\n").values, (std::vector<float>{1, 2, 3}));
    EXPECT_EQ(parse_template_csv("1\r\n2\r\n").values, (std::vector<float>{1, 2}));
    const Template t = parse_template_csv("a,b\n1,2\n3,4\n");
    EXPECT_EQ(t.channels, 2u);
    EXPECT_EQ(t.length(), 2u);
    EXPECT_EQ(t.options.threshold, 0);   // none in the file: the caller gives one
}

TEST(DtwTemplateCsv, RefusesBadFilesWithTheLine)
{
    auto reason = [](const std::string& text) {
        try {
            parse_template_csv(text, "t.csv");
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_NE(reason("").find("no samples"), std::string::npos);
    EXPECT_NE(reason("value\n").find("no samples"), std::string::npos);
    EXPECT_NE(reason("1\nabc\n").find("line 2"), std::string::npos);
    EXPECT_NE(reason("1\nnan\n").find("not finite"), std::string::npos);
    EXPECT_NE(reason("1,2\n3\n").find("line 2: 1 fields, expected 2"), std::string::npos);
    EXPECT_NE(reason("# niw-dtw colour=red\n1\n").find("unknown setting"), std::string::npos);
    EXPECT_NE(reason("# niw-dtw threshold=x\n1\n").find("threshold"), std::string::npos);
    std::string big = "value\n";
    for (std::size_t i = 0; i <= kMaxTemplateLength; ++i) big += "1\n";
    EXPECT_NE(reason(big).find("limit"), std::string::npos);
    EXPECT_THROW(load_template_csv("/nonexistent/t.csv"), std::invalid_argument);
    for (const char* bad : {"", "1\nabc\n", "1,2\n3\n"}) EXPECT_EQ(reason(bad).find('\n'), std::string::npos);
}
