#include "core/config.h"

#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace ddvnb {
namespace {

constexpr const char* kYaml = R"(
name: lite
train:
  epochs: 10
  lr: 1.0e-4
  batch_size: 4
  amsgrad: false
widths: [16, 32]
)";

struct TrainOptions {
  int epochs = 0;
  double lr = 0;
  int batch_size = 0;
  bool amsgrad = true;
  int seed = 0;
};

TrainOptions ReadTrain(const ConfigReader& reader) {
  const ConfigReader train = reader.Section("train");
  TrainOptions options;
  options.epochs = train.Get<int>("epochs");
  options.lr = train.Get<double>("lr");
  options.batch_size = train.Get<int>("batch_size");
  options.amsgrad = train.Get<bool>("amsgrad");
  options.seed = train.Get<int>("seed", 7);
  return options;
}

TEST(Config, ReadsTypedValuesAndDefaults) {
  const ConfigReader reader = ConfigReader::FromString(kYaml, "lite.yaml");
  const TrainOptions options = ReadTrain(reader);
  EXPECT_EQ(options.epochs, 10);
  EXPECT_DOUBLE_EQ(options.lr, 1e-4);
  EXPECT_FALSE(options.amsgrad);
  EXPECT_EQ(options.seed, 7);
  EXPECT_EQ(reader.Get<std::string>("name"), "lite");
  EXPECT_EQ(reader.Get<std::vector<int>>("widths"), (std::vector<int>{16, 32}));
  EXPECT_EQ(reader.Get<int>("train.epochs"), 10);  // dotted paths reach into mappings
  EXPECT_NO_THROW(reader.CheckNoUnknownKeys());
}

TEST(Config, TypoedKeyIsNamed) {
  std::string yaml = kYaml;
  yaml.insert(yaml.find("  lr:"), "  epocs: 3\n");
  const ConfigReader reader = ConfigReader::FromString(yaml, "lite.yaml");
  ReadTrain(reader);
  reader.Get<std::string>("name");
  reader.Get<std::vector<int>>("widths");
  EXPECT_ERROR_MENTIONS(reader.CheckNoUnknownKeys(), "lite.yaml", "unknown key 'train.epocs'");
}

TEST(Config, UnreadTopLevelSectionIsUnknown) {
  const ConfigReader reader = ConfigReader::FromString("a: 1\nextra:\n  b: 2\n", "x.yaml");
  reader.Get<int>("a");
  EXPECT_ERROR_MENTIONS(reader.CheckNoUnknownKeys(), "x.yaml", "unknown key 'extra'");
}

TEST(Config, MissingKeyIsNamed) {
  const ConfigReader reader = ConfigReader::FromString("train:\n  lr: 0.1\n", "pose.yaml");
  EXPECT_ERROR_MENTIONS(reader.Section("train").Get<int>("epochs"), "pose.yaml", "missing key 'train.epochs'");
  EXPECT_ERROR_MENTIONS(reader.Section("model"), "pose.yaml", "missing key 'model'");
}

TEST(Config, WrongTypeIsNamed) {
  const ConfigReader reader =
      ConfigReader::FromString("epochs: ten\nlr: [1, 2]\nflag: maybe\nsection: 3\nratio: 2.5\n", "bad.yaml");
  EXPECT_ERROR_MENTIONS(reader.Get<int>("epochs"), "bad.yaml", "'epochs'", "an integer", "ten");
  EXPECT_ERROR_MENTIONS(reader.Get<double>("lr"), "bad.yaml", "'lr'", "a number", "a list");
  EXPECT_ERROR_MENTIONS(reader.Get<bool>("flag"), "bad.yaml", "'flag'", "true or false");
  EXPECT_ERROR_MENTIONS(reader.Section("section"), "bad.yaml", "'section'", "a mapping");
  EXPECT_ERROR_MENTIONS(reader.Get<int>("ratio"), "bad.yaml", "an integer", "2.5");
}

TEST(Config, MalformedYamlNamesTheLine) {
  EXPECT_ERROR_MENTIONS(ConfigReader::FromString("a: 1\nb: [1, 2\n", "broken.yaml"), "broken.yaml", "malformed");
  EXPECT_ERROR_MENTIONS(ConfigReader::FromString("- 1\n- 2\n", "list.yaml"), "list.yaml", "mapping");
}

TEST(Config, AKeyGivenTwiceIsNamedWithItsLine) {
  // yaml-cpp would read the first value and drop the second without a word.
  EXPECT_ERROR_MENTIONS(ConfigReader::FromString("tracker:\n  m: 10\n  mode: er\n  m: 3\n", "twice.yaml"),
                        "twice.yaml:4", "'tracker.m'", "twice");
  EXPECT_ERROR_MENTIONS(ConfigReader::FromString("a: 1\nb: 2\na: 1\n", "top.yaml"), "top.yaml:3", "'a'");
  EXPECT_ERROR_MENTIONS(ConfigReader::FromString("l:\n  - {x: 1, x: 2}\n", "list.yaml"), "'l.x'");
  EXPECT_ERROR_MENTIONS(ConfigReader::FromString("? [a, b]\n: 1\n", "complex.yaml"), "complex.yaml:1", "plain name");
  // The same name in two sections is two keys.
  const ConfigReader reader = ConfigReader::FromString("a: {m: 1}\nb: {m: 2}\n", "ok.yaml");
  EXPECT_EQ(reader.Get<int>("b.m"), 2);
}

TEST(Config, OverridesReplaceAndAreCheckedTheSameWay) {
  const ConfigReader reader =
      ConfigReader::FromString(kYaml, "lite.yaml", {"train.epochs=3", "train.lr=0.5", "train.seed=11"});
  const TrainOptions options = ReadTrain(reader);
  EXPECT_EQ(options.epochs, 3);
  EXPECT_DOUBLE_EQ(options.lr, 0.5);
  EXPECT_EQ(options.seed, 11);
  reader.Get<std::string>("name");
  reader.Get<std::vector<int>>("widths");
  EXPECT_NO_THROW(reader.CheckNoUnknownKeys());
  // The effective config holds the overrides.
  const ConfigReader again = ConfigReader::FromString(reader.EffectiveYaml(), "effective.yaml");
  EXPECT_EQ(again.Get<int>("train.epochs"), 3);

  const ConfigReader typo = ConfigReader::FromString(kYaml, "lite.yaml", {"train.epocs=3"});
  ReadTrain(typo);
  typo.Get<std::string>("name");
  typo.Get<std::vector<int>>("widths");
  EXPECT_ERROR_MENTIONS(typo.CheckNoUnknownKeys(), "--set train.epocs=3", "unknown key 'train.epocs'");

  const ConfigReader wrong = ConfigReader::FromString(kYaml, "lite.yaml", {"train.epochs=many"});
  EXPECT_ERROR_MENTIONS(ReadTrain(wrong), "--set train.epochs=many", "an integer");
}

TEST(Config, MalformedOverrides) {
  EXPECT_ERROR_MENTIONS(ParseOverride("train.epochs"), "dotted.key=value");
  EXPECT_ERROR_MENTIONS(ParseOverride("=3"), "dotted.key=value");
  EXPECT_ERROR_MENTIONS(ParseOverride("a..b=3"), "dotted.key=value");
  EXPECT_ERROR_MENTIONS(ConfigReader::FromString(kYaml, "lite.yaml", {"name.x=1"}), "--set name.x=1", "not a mapping");
}

// A "billion laughs" file of under 1 KB: nine levels of nine aliases each expand to 9^9 scalars, which the
// duplicate-key walk visited one by one (it hung every command that reads YAML).
TEST(Config, AnAliasIsRefusedBeforeTheTreeIsWalked) {
  std::string bomb = "a: &a [x, x, x, x, x, x, x, x, x]\n";
  for (char level = 'b'; level <= 'i'; ++level) {
    const char below = static_cast<char>(level - 1);
    bomb += Cat(level, ": &", level, " [");
    for (int i = 0; i < 9; ++i) bomb += Cat(i ? ", " : "", "*", below);
    bomb += "]\n";
  }
  ASSERT_LT(bomb.size(), 1024u);
  EXPECT_ERROR_MENTIONS(ConfigReader::FromString(bomb, "bomb.yaml"), "bomb.yaml:2", "aliases");
  EXPECT_ERROR_MENTIONS(ConfigReader::FromString("a: 1\n", "ok.yaml", {"b=[&x 1, *x]"}), "--set b=[&x 1, *x]", "aliases");
  // An anchor alone is harmless and stays accepted.
  EXPECT_EQ(ConfigReader::FromString("a: &one 1\n", "anchor.yaml").Get<int>("a"), 1);
}

TEST(Config, ASecondDocumentIsRefused) {
  EXPECT_ERROR_MENTIONS(ConfigReader::FromString("a: 1\n---\na: 2\n", "two.yaml"), "two.yaml:2", "second YAML document");
}

// One rule for every number: before, a NaN passed every `x > 0` check some keys made by being false both ways.
TEST(Config, NotANumberAndInfinityAreRefusedForEveryNumericKey) {
  for (const char* value : {".nan", ".inf", "-.inf", ".NaN"}) {
    const ConfigReader reader = ConfigReader::FromString(Cat("lost_ncc: ", value, "\nedges: [1, ", value, "]\n"), "t.yaml");
    EXPECT_ERROR_MENTIONS(reader.Get<double>("lost_ncc"), "t.yaml", "lost_ncc", "a finite number", value);
    EXPECT_ERROR_MENTIONS(reader.Get<double>("lost_ncc", 0.5), "lost_ncc", "a finite number");
    EXPECT_ERROR_MENTIONS(reader.Get<std::vector<double>>("edges"), "edges", "a finite number");
    EXPECT_ERROR_MENTIONS(ConfigReader::FromString("a: 1\n", "t.yaml", {Cat("a=", value)}).Get<double>("a"),
                          Cat("--set a=", value), "a finite number");
  }
  EXPECT_DOUBLE_EQ(ConfigReader::FromString("x: 1e300\n", "t.yaml").Get<double>("x"), 1e300);
}

// `--set path.frames=` unset the key, and the default (300) was used where the file said 12.
TEST(Config, AnOverrideWithoutAValueIsRefused) {
  for (const char* assignment : {"train.epochs=", "train.epochs=~", "train.epochs=null", "train.epochs=  "})
    EXPECT_ERROR_MENTIONS(ConfigReader::FromString(kYaml, "lite.yaml", {assignment}), Cat("--set ", assignment),
                          "no value");
  EXPECT_EQ(ConfigReader::FromString(kYaml, "lite.yaml", {"name=''"}).Get<std::string>("name"), "");  // a value
}

TEST(Config, FromFileNamesTheFile) {
  testing::TempDir dir;
  EXPECT_ERROR_MENTIONS(ConfigReader::FromFile(dir.Path("nope.yaml")), "nope.yaml");
}

}  // namespace
}  // namespace ddvnb
