#include "duet/human/anthropometry.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <utility>

#include "duet/input_error.h"

namespace duet::human {
namespace {

constexpr const char* kDeLevaFileName = "anthropometry_deleva1996.csv";

// The CSV columns, all required; their order in the file is free.
constexpr std::array<const char*, 12> kColumns = {
    "segment",         "sex",           "definition",         "proximal_landmark",
    "distal_landmark", "mass_fraction", "length_fraction",    "length_m_reference",
    "com_fraction_from_proximal",       "rgyr_sagittal",      "rgyr_transverse",
    "rgyr_longitudinal"};
constexpr double kUnbounded = std::numeric_limits<double>::infinity();

// De Leva's trunk sub-segments partition the trunk, so a whole-body sum must skip them.
constexpr std::array<const char*, 3> kTrunkParts = {"upper_trunk", "middle_trunk",
                                                    "lower_trunk"};
constexpr std::array<const char*, 6> kLimbSegments = {"upper_arm", "forearm", "hand",
                                                      "thigh",     "shank",   "foot"};

template <std::size_t N>
bool contains(const std::array<const char*, N>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  const auto last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, ',')) fields.push_back(trim(field));
  if (!line.empty() && line.back() == ',') fields.emplace_back();  // getline drops it
  return fields;
}

std::string formatNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// Where in the file a value came from, for one-line error messages.
struct Location {
  const std::filesystem::path& path;
  int line;
  std::string prefix() const { return path.string() + ":" + std::to_string(line) + ": "; }
};

// Column name -> field index, from the header row.
using ColumnIndex = std::map<std::string, std::size_t>;

ColumnIndex parseHeader(const std::string& line, const Location& where) {
  const auto fields = splitFields(line);
  ColumnIndex index;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (!index.emplace(fields[i], i).second)
      throw InputError(where.prefix() + "column '" + fields[i] + "' appears twice");
  }
  for (const char* column : kColumns) {
    if (index.count(column) == 0)
      throw InputError(where.prefix() + "header has no column '" + column + "'");
  }
  return index;
}

// One row's fields, looked up by column name.
class RowReader {
 public:
  RowReader(const std::vector<std::string>& fields, const ColumnIndex& columns,
            const Location& where)
      : fields_(fields), columns_(columns), where_(where) {}

  std::string getText(const char* column) const {
    const std::string& text = fields_[columns_.at(column)];
    if (text.empty()) throw InputError(where_.prefix() + column + " is empty");
    return text;
  }

  // from_chars is locale-independent and rejects trailing junk such as "0.1x".
  double getFraction(const char* column, double min, double max) const {
    const std::string text = getText(column);
    double value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
      throw InputError(where_.prefix() + column + ": '" + text + "' is not a number");
    if (value < min || value > max)
      throw InputError(where_.prefix() + column + ": " + text + " is not in " +
                       formatNumber(min) + ".." + formatNumber(max));
    return value;
  }

  Sex getSex() const {
    const std::string text = getText("sex");
    try {
      return parseSex(text);
    } catch (const InputError&) {
      throw InputError(where_.prefix() + "sex: '" + text + "' is not one of male, female");
    }
  }

  Definition getDefinition() const {
    const std::string text = getText("definition");
    if (text == "primary") return Definition::Primary;
    if (text == "alternate") return Definition::Alternate;
    throw InputError(where_.prefix() + "definition: '" + text +
                     "' is not one of primary, alternate");
  }

 private:
  const std::vector<std::string>& fields_;
  const ColumnIndex& columns_;
  const Location& where_;
};

Segment parseRow(const std::string& line, const ColumnIndex& columns, const Location& where) {
  const auto fields = splitFields(line);
  if (fields.size() != columns.size())
    throw InputError(where.prefix() + "expected " + std::to_string(columns.size()) +
                     " fields, got " + std::to_string(fields.size()));
  const RowReader row(fields, columns, where);
  Segment segment;
  segment.name = row.getText("segment");
  segment.sex = row.getSex();
  segment.definition = row.getDefinition();
  segment.proximal_landmark = row.getText("proximal_landmark");
  segment.distal_landmark = row.getText("distal_landmark");
  // Fractions of body mass, stature or segment length can't exceed 1; radii of gyration
  // can (a wide, short segment), so only their sign is checked.
  segment.mass_fraction = row.getFraction("mass_fraction", 0, 1);
  segment.length_fraction = row.getFraction("length_fraction", 0, 1);
  segment.length_m_reference = row.getFraction("length_m_reference", 0, 3);
  segment.com_fraction_from_proximal = row.getFraction("com_fraction_from_proximal", 0, 1);
  segment.rgyr_sagittal = row.getFraction("rgyr_sagittal", 0, kUnbounded);
  segment.rgyr_transverse = row.getFraction("rgyr_transverse", 0, kUnbounded);
  segment.rgyr_longitudinal = row.getFraction("rgyr_longitudinal", 0, kUnbounded);
  return segment;
}

bool isSamePrimary(const Segment& a, const Segment& b) {
  return a.definition == Definition::Primary && b.definition == Definition::Primary &&
         a.name == b.name && a.sex == b.sex;
}

// segment() must be unambiguous, so a second primary row for a name and sex is an error.
void checkUniquePrimary(const std::vector<Segment>& rows, const Segment& row,
                        const Location& where) {
  const bool duplicate = std::any_of(rows.begin(), rows.end(), [&](const Segment& other) {
    return isSamePrimary(other, row);
  });
  if (duplicate)
    throw InputError(where.prefix() + "second primary row for " + row.name + " (" +
                     toString(row.sex) + ")");
}

void checkPositive(const char* what, double value, const char* unit) {
  if (!(value > 0) || !std::isfinite(value))
    throw InputError(std::string(what) + ": " + formatNumber(value) + " " + unit +
                     " is not positive");
}

}  // namespace

Sex parseSex(const std::string& text) {
  if (text == "male") return Sex::Male;
  if (text == "female") return Sex::Female;
  throw InputError("--sex: '" + text + "' is not one of male, female");
}

std::string toString(Sex sex) { return sex == Sex::Male ? "male" : "female"; }

bool isBilateral(const std::string& segment_name) {
  return contains(kLimbSegments, segment_name);
}

AnthropometryTable::AnthropometryTable(std::filesystem::path path, std::vector<Segment> rows)
    : path_(std::move(path)), rows_(std::move(rows)) {}

AnthropometryTable AnthropometryTable::loadFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open anthropometry table");
  ColumnIndex columns;
  std::vector<Segment> rows;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    const std::string text = trim(line);
    if (text.empty() || text.front() == '#') continue;
    const Location where{path, line_no};
    if (columns.empty()) {
      columns = parseHeader(text, where);
      continue;
    }
    Segment row = parseRow(text, columns, where);
    checkUniquePrimary(rows, row, where);
    rows.push_back(std::move(row));
  }
  if (rows.empty()) throw InputError(path.string() + ": no segment rows");
  return AnthropometryTable(path, std::move(rows));
}

std::filesystem::path AnthropometryTable::findDefaultFile() {
  namespace fs = std::filesystem;
  if (const char* dir = std::getenv("DUET_DATA_DIR"); dir != nullptr && *dir != '\0') {
    const fs::path file = fs::path(dir) / kDeLevaFileName;
    if (!fs::exists(file))
      throw InputError(std::string("DUET_DATA_DIR: '") + dir + "' has no " + kDeLevaFileName);
    return file;
  }
#ifdef DUET_SOURCE_DATA_DIR
  // Lets build-tree binaries and tests run without installing.
  const fs::path source_file = fs::path(DUET_SOURCE_DATA_DIR) / kDeLevaFileName;
  if (fs::exists(source_file)) return source_file;
#endif
#ifndef DUET_INSTALL_DATA_DIR
#error "human/CMakeLists.txt must define DUET_INSTALL_DATA_DIR"
#endif
  return fs::path(DUET_INSTALL_DATA_DIR) / kDeLevaFileName;
}

const AnthropometryTable& AnthropometryTable::deLeva1996() {
  static const AnthropometryTable table = loadFile(findDefaultFile());
  return table;
}

const Segment& AnthropometryTable::segment(const std::string& name, Sex sex) const {
  for (const Segment& row : rows_) {
    if (row.definition == Definition::Primary && row.name == name && row.sex == sex)
      return row;
  }
  throw InputError("segment '" + name + "' (" + toString(sex) + ") is not a primary row of " +
                   path_.string());
}

std::vector<Segment> AnthropometryTable::primarySegments(Sex sex) const {
  std::vector<Segment> result;
  for (const Segment& row : rows_) {
    if (row.definition == Definition::Primary && row.sex == sex &&
        !contains(kTrunkParts, row.name))
      result.push_back(row);
  }
  return result;
}

double AnthropometryTable::calcSegmentMass(const std::string& name, Sex sex,
                                           double body_mass_kg) const {
  checkPositive("body mass", body_mass_kg, "kg");
  return segment(name, sex).mass_fraction * body_mass_kg;
}

double AnthropometryTable::calcSegmentLength(const std::string& name, Sex sex,
                                             double stature_m) const {
  checkPositive("stature", stature_m, "m");
  return segment(name, sex).length_fraction * stature_m;
}

}  // namespace duet::human
