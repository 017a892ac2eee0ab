#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace duet::human {

/// Sex of the reference population a segment row belongs to (de Leva reports both).
enum class Sex { Male, Female };

/// Parses "male" or "female" (lower case, as in the CSV and on the command line).
/// @throws duet::InputError "--sex: 'x' is not one of male, female".
Sex parseSex(const std::string& text);

/// "male" or "female".
std::string toString(Sex sex);

/// Which half of de Leva's Table 4 a row comes from. Primary rows are the ones whose masses
/// sum to the whole body; alternate rows describe the same mass between other landmarks.
enum class Definition { Primary, Alternate };

/// One row of an anthropometric table: a single segment (one limb, not a pair) of one sex
/// between two landmarks. All fractions are dimensionless.
struct Segment {
  std::string name;               ///< e.g. "thigh", "upper_trunk".
  Sex sex = Sex::Male;
  Definition definition = Definition::Primary;
  std::string proximal_landmark;  ///< Proximal/cranial end, e.g. "HJC" (CSV header lists codes).
  std::string distal_landmark;    ///< Distal/caudal end, e.g. "KJC".
  double mass_fraction = 0;       ///< Segment mass / body mass.
  double length_fraction = 0;     ///< Segment length / stature.
  double length_m_reference = 0;  ///< Mean segment length of the reference subject, m.
  /// CoM distance from the proximal landmark / segment length (head: from the vertex,
  /// foot: from the heel).
  double com_fraction_from_proximal = 0;
  /// Radii of gyration about the CoM / segment length. Sagittal: about the antero-posterior
  /// axis; transverse: about the medio-lateral axis; longitudinal: about the long axis.
  double rgyr_sagittal = 0;
  double rgyr_transverse = 0;
  double rgyr_longitudinal = 0;
};

/// True for segments a body has two of (arms and legs), false for head and trunk parts.
bool isBilateral(const std::string& segment_name);

/// An anthropometric table of segment mass, length, CoM and inertia fractions, as read from a
/// CSV with the columns of human/data/anthropometry_deleva1996.csv ('#' lines are comments).
class AnthropometryTable {
 public:
  /// Reads a table from a CSV file.
  /// @throws duet::InputError naming the file (and line) if it cannot be read, a column is
  ///         missing, a row has the wrong number of fields, a value is not a number or out of
  ///         range, or two primary rows share a segment name and sex.
  static AnthropometryTable loadFile(const std::filesystem::path& path);

  /// De Leva (1996), loaded once from findDefaultFile().
  /// @throws duet::InputError if the installed file is missing or malformed.
  static const AnthropometryTable& deLeva1996();

  /// Where deLeva1996() reads from: $DUET_DATA_DIR if set, else the source tree's human/data
  /// if it exists, else the installed <datadir>/duet/data.
  /// @throws duet::InputError if $DUET_DATA_DIR is set but does not hold the file.
  static std::filesystem::path findDefaultFile();

  /// The file this table was read from.
  const std::filesystem::path& getPath() const { return path_; }

  /// All rows, in file order.
  const std::vector<Segment>& getRows() const { return rows_; }

  /// The primary-definition row for a segment.
  /// @throws duet::InputError if the table has no primary row for this name and sex.
  const Segment& segment(const std::string& name, Sex sex) const;

  /// The primary rows that together make up the whole body, each once: head, trunk and one
  /// of each limb segment (count isBilateral() ones twice). Trunk sub-segments are left out
  /// because they partition the trunk.
  std::vector<Segment> primarySegments(Sex sex) const;

  /// Segment mass, kg, for a body of the given mass, kg.
  /// @throws duet::InputError if body_mass_kg is not positive or the segment is unknown.
  double calcSegmentMass(const std::string& name, Sex sex, double body_mass_kg) const;

  /// Segment length between its landmarks, m, for a body of the given stature, m (de Leva's
  /// lengths are fractions of stature, so this is length_fraction * stature).
  /// @throws duet::InputError if stature_m is not positive or the segment is unknown.
  double calcSegmentLength(const std::string& name, Sex sex, double stature_m) const;

 private:
  AnthropometryTable(std::filesystem::path path, std::vector<Segment> rows);

  std::filesystem::path path_;
  std::vector<Segment> rows_;
};

}  // namespace duet::human
