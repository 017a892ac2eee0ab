#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "duet/human/anthropometry.h"
#include "duet/input_error.h"

namespace {

using duet::InputError;
using duet::human::AnthropometryTable;
using duet::human::Sex;

// Reference subjects from the CSV header (de Leva 1996 via Zatsiorsky-Seluyanov), m.
constexpr double kMaleStature = 1.741;
constexpr double kFemaleStature = 1.735;

const AnthropometryTable& deLeva() { return AnthropometryTable::deLeva1996(); }

// Whole body = head + trunk + 2 arms + 2 legs; primarySegments() lists each limb part once.
double sumPrimaryMassFractions(Sex sex) {
  double sum = 0;
  for (const auto& segment : deLeva().primarySegments(sex))
    sum += segment.mass_fraction * (duet::human::isBilateral(segment.name) ? 2 : 1);
  return sum;
}

double sumTrunkParts(Sex sex) {
  return deLeva().segment("upper_trunk", sex).mass_fraction +
         deLeva().segment("middle_trunk", sex).mass_fraction +
         deLeva().segment("lower_trunk", sex).mass_fraction;
}

// A CSV file in the test temp dir, removed when the test ends.
class TempCsv {
 public:
  explicit TempCsv(const std::string& contents) {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::path(testing::TempDir()) /
            ("duet_anthro_" + std::to_string(getpid()) + "_" + std::to_string(counter++) +
             ".csv");
    std::ofstream(path_) << contents;
  }
  ~TempCsv() { std::filesystem::remove(path_); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

const char* kHeader =
    "# comment line\n"
    "segment,sex,definition,proximal_landmark,distal_landmark,mass_fraction,length_fraction,"
    "length_m_reference,com_fraction_from_proximal,rgyr_sagittal,rgyr_transverse,"
    "rgyr_longitudinal\n";

// Message of the InputError that loading `contents` throws, or "" if none.
std::string loadError(const TempCsv& csv) {
  try {
    AnthropometryTable::loadFile(csv.path());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(HumanAnthropometry, PrimarySegmentsSumToWholeBody) {
  EXPECT_NEAR(sumPrimaryMassFractions(Sex::Male), 1.000, 1e-3);
  EXPECT_NEAR(sumPrimaryMassFractions(Sex::Female), 0.9999, 1e-3);
  EXPECT_EQ(deLeva().primarySegments(Sex::Male).size(), 8u);  // head, trunk, 6 limb parts
}

TEST(HumanAnthropometry, TrunkPartsSumToTrunk) {
  EXPECT_NEAR(sumTrunkParts(Sex::Male), 0.4346, 1e-3);
  EXPECT_NEAR(sumTrunkParts(Sex::Female), 0.4257, 1e-3);
  EXPECT_NEAR(sumTrunkParts(Sex::Male), deLeva().segment("trunk", Sex::Male).mass_fraction,
              1e-3);
}

TEST(HumanAnthropometry, SegmentReturnsPrimaryRowWithLandmarks) {
  const auto& trunk = deLeva().segment("trunk", Sex::Female);
  EXPECT_EQ(trunk.definition, duet::human::Definition::Primary);
  EXPECT_EQ(trunk.proximal_landmark, "SUPR");
  EXPECT_EQ(trunk.distal_landmark, "MIDH");
  EXPECT_DOUBLE_EQ(trunk.rgyr_longitudinal, 0.171);
  EXPECT_THROW(deLeva().segment("tail", Sex::Male), InputError);
}

TEST(HumanAnthropometry, ScalesMassAndLengthByBody) {
  EXPECT_NEAR(deLeva().calcSegmentMass("thigh", Sex::Male, 80.0), 0.1416 * 80.0, 1e-12);
  EXPECT_NEAR(deLeva().calcSegmentLength("thigh", Sex::Male, 1.80), 0.2425 * 1.80, 1e-12);
  EXPECT_THROW(deLeva().calcSegmentMass("thigh", Sex::Male, 0.0), InputError);
  EXPECT_THROW(deLeva().calcSegmentLength("thigh", Sex::Male, -1.0), InputError);
}

// length_fraction * reference stature must give the tabulated reference length.
TEST(HumanAnthropometry, LengthFractionsMatchReferenceLengths) {
  for (const auto& row : deLeva().getRows()) {
    const double stature = row.sex == Sex::Male ? kMaleStature : kFemaleStature;
    EXPECT_NEAR(row.length_fraction * stature, row.length_m_reference, 1e-3)
        << row.name << " " << duet::human::toString(row.sex);
  }
}

TEST(HumanAnthropometry, MalformedRowNamesFileAndLine) {
  const TempCsv csv(std::string(kHeader) + "head,male,primary,VERT,MIDG,0.0694\n");
  const std::string message = loadError(csv);
  EXPECT_NE(message.find(csv.path().string() + ":3:"), std::string::npos) << message;
}

TEST(HumanAnthropometry, NonNumericValueNamesFileLineAndValue) {
  const TempCsv csv(std::string(kHeader) +
                    "head,male,primary,VERT,MIDG,0.0694,0.1168,0.2033,0.5976,0.362,0.376,0.312\n"
                    "hand,male,primary,WJC,MET3,abc,0.0495,0.0862,0.7900,0.628,0.513,0.401\n");
  const std::string message = loadError(csv);
  EXPECT_NE(message.find(csv.path().string() + ":4:"), std::string::npos) << message;
  EXPECT_NE(message.find("mass_fraction"), std::string::npos) << message;
  EXPECT_NE(message.find("'abc'"), std::string::npos) << message;
}

TEST(HumanAnthropometry, MissingFileThrowsInputError) {
  EXPECT_THROW(AnthropometryTable::loadFile("/nonexistent/duet/anthropometry.csv"), InputError);
}

TEST(HumanAnthropometry, ParseSex) {
  EXPECT_EQ(duet::human::parseSex("male"), Sex::Male);
  EXPECT_EQ(duet::human::parseSex("female"), Sex::Female);
  try {
    duet::human::parseSex("x");
    FAIL() << "parseSex(\"x\") did not throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--sex: 'x' is not one of male, female");
  }
}

}  // namespace
