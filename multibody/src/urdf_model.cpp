#include "duet/multibody/urdf_model.h"

#include <Eigen/Dense>
#include <console_bridge/console.h>
#include <iconv.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cerrno>
#include <cctype>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "duet/input_error.h"

namespace duet::multibody {
namespace {

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw InputError(source + ": " + what);
}

/// Collects urdfdom's console_bridge errors so they can be reported as one line. All of them:
/// the first is often generic ("Unable to parse component [nan]"), a later one names the
/// element ("Malformed parent origin element for joint [j]").
class CapturingOutput : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    if (!errors.empty()) errors += "; ";
    errors += text;
  }
  std::string errors;  ///< "; "-separated
};

class ScopedCapture {
 public:
  ScopedCapture() { console_bridge::useOutputHandler(&output_); }
  ~ScopedCapture() { console_bridge::restorePreviousOutputHandler(); }
  const std::string& errors() const { return output_.errors; }

 private:
  CapturingOutput output_;
};

std::string attr(const TiXmlElement* e, const char* name) {
  const char* v = e->Attribute(name);
  return v ? v : "";
}

/// Structural checks urdfdom does not make: unique names, one parent per link, one root, no
/// cycles. Reports file, line and element.
/// The value of the name="..." attribute in a start tag's attribute text, or "", cut to 80
/// characters for the message. A scan, not std::regex: libstdc++'s matcher recurses once per
/// character and overflows the stack on long attribute text (GCC bug 86164).
std::string nameAttribute(const std::string& attributes) {
  const std::size_t n = attributes.size();
  for (std::size_t i = 0; i < n;) {
    while (i < n && std::isspace(static_cast<unsigned char>(attributes[i]))) ++i;
    const std::size_t key = i;
    while (i < n && attributes[i] != '=' && !std::isspace(static_cast<unsigned char>(attributes[i]))) ++i;
    const std::string name = attributes.substr(key, i - key);
    while (i < n && std::isspace(static_cast<unsigned char>(attributes[i]))) ++i;
    if (i >= n || attributes[i] != '=') {  // a word without a value: skip it
      if (i == key) ++i;
      continue;
    }
    ++i;
    while (i < n && std::isspace(static_cast<unsigned char>(attributes[i]))) ++i;
    if (i >= n || (attributes[i] != '"' && attributes[i] != '\'')) return "";
    const char quote = attributes[i++];
    const std::size_t end = attributes.find(quote, i);
    if (end == std::string::npos) return "";
    if (name == "name") {
      const std::string value = attributes.substr(i, end - i);
      return value.size() > 80 ? value.substr(0, 80) + "..." : value;
    }
    i = end + 1;
  }
  return "";
}

/// URDF nests five elements deep (robot, link, visual, geometry, box); TinyXML parses nested
/// elements recursively, so text nested past this is refused before it reaches TinyXML.
constexpr std::size_t kMaxXmlDepth = 64;

/// For malformed XML (TinyXML names neither the element nor where it began): the innermost
/// element left open at the first mismatched end tag or at the end of the text, as
/// "link 'upper_link' opened at line 7 is not closed"; "" when every element is closed.
/// With `too_deep`, stops at the first element nested deeper than kMaxXmlDepth, sets it, and
/// names that element.
std::string findUnclosedElement(const std::string& xml, bool* too_deep = nullptr) {
  struct Open {
    std::string tag, name;
    int line;
  };
  std::vector<Open> open;
  int line = 1;
  std::size_t i = 0;
  const std::size_t n = xml.size();
  auto advanceTo = [&](std::size_t to) {
    for (; i < to && i < n; ++i)
      if (xml[i] == '\n') ++line;
  };
  auto skipPast = [&](const std::string& end) {
    const std::size_t e = xml.find(end, i);
    advanceTo(e == std::string::npos ? n : e + end.size());
  };
  auto describe = [](const Open& o, const std::string& problem) {
    return o.tag.substr(0, 80) + (o.name.empty() ? "" : " '" + o.name + "'") + " opened at line " +
           std::to_string(o.line) + " " + problem;
  };
  while (i < n) {
    if (xml[i] != '<') {
      advanceTo(i + 1);
      continue;
    }
    if (xml.compare(i, 4, "<!--") == 0) {
      skipPast("-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      skipPast("]]>");
    } else if (xml.compare(i, 2, "<?") == 0) {
      skipPast("?>");
    } else if (xml.compare(i, 2, "<!") == 0) {
      skipPast(">");
    } else {
      const bool closing = i + 1 < n && xml[i + 1] == '/';
      const int tag_line = line;
      std::size_t k = i + (closing ? 2 : 1);
      const std::size_t tag_begin = k;
      while (k < n && !std::isspace(static_cast<unsigned char>(xml[k])) && xml[k] != '>' &&
             xml[k] != '/')
        ++k;
      const std::string tag = xml.substr(tag_begin, k - tag_begin);
      std::size_t e = k;
      for (char quote = 0; e < n; ++e) {
        const char c = xml[e];
        if (quote) {
          if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
          quote = c;
        } else if (c == '>') {
          break;
        }
      }
      const std::string attributes = xml.substr(k, e - k);
      if (e >= n) return describe({tag, nameAttribute(attributes), tag_line}, "has no closing '>'");
      advanceTo(e + 1);
      if (closing) {
        if (open.empty()) return "";
        if (open.back().tag != tag)
          return describe(open.back(), "is not closed (found </" + tag + "> at line " +
                                           std::to_string(tag_line) + ")");
        open.pop_back();
      } else if (attributes.empty() || attributes.back() != '/') {
        open.push_back({tag, nameAttribute(attributes), tag_line});
        if (too_deep && open.size() > kMaxXmlDepth) {
          *too_deep = true;
          return describe(open.back(), "nests deeper than " + std::to_string(kMaxXmlDepth) + " elements");
        }
      }
    }
  }
  return open.empty() ? "" : describe(open.back(), "is not closed (end of file)");
}

/// urdfdom passes some of the file's text (a number it cannot read) to console_bridge as a
/// printf format: a '%' there is read as a conversion, and "%n" writes through a garbage
/// pointer (fuzz finding: <origin xyz="0 n%n 0"> crashed in vsnprintf). No URDF value needs a
/// '%', so one outside a comment is refused before urdfdom sees the text.
void checkNoPercent(const std::string& xml, const std::string& source) {
  int line = 1;
  for (std::size_t i = 0; i < xml.size(); ++i) {
    if (xml.compare(i, 4, "<!--") == 0) {
      const std::size_t end = xml.find("-->", i + 4);
      const std::size_t stop = end == std::string::npos ? xml.size() : end + 3;
      line += int(std::count(xml.begin() + long(i), xml.begin() + long(stop), '\n'));
      i = stop - 1;
    } else if (xml[i] == '\n') {
      ++line;
    } else if (xml[i] == '%') {
      fail(source, "line " + std::to_string(line) + ": '%' is not accepted outside comments (urdfdom would read it as a format)");
    }
  }
}

/// TinyXML (ours and urdfdom's) steps over a UTF-8 sequence by its lead byte's length without
/// looking for the end of the text, so a lead byte among the last bytes makes it read past the
/// buffer (a heap overflow ASan found by fuzzing). Refuse text that is not UTF-8 first, naming
/// the line; glibc's iconv decodes it (to UTF-32) and says where it stops.
void checkUtf8(const std::string& xml, const std::string& source) {
  iconv_t cd = iconv_open("UTF-32LE", "UTF-8");
  if (cd == reinterpret_cast<iconv_t>(-1)) throw std::runtime_error("iconv: no UTF-8 decoder");
  char* in = const_cast<char*>(xml.data());
  std::size_t in_left = xml.size();
  std::vector<char> buffer(4096);
  bool bad = false;
  while (in_left > 0 && !bad) {
    char* out = buffer.data();
    std::size_t out_left = buffer.size();
    if (iconv(cd, &in, &in_left, &out, &out_left) == std::size_t(-1) && errno != E2BIG) bad = true;
  }
  iconv_close(cd);
  if (!bad) return;
  const std::size_t at = xml.size() - in_left;
  const long line = 1 + std::count(xml.begin(), xml.begin() + long(at), '\n');
  fail(source, "line " + std::to_string(line) + ": not UTF-8 (byte " + std::to_string(at) + ", counting from 0)");
}

void checkTreeStructure(const std::string& xml, const std::string& source) {
  bool too_deep = false;
  if (const std::string deep = findUnclosedElement(xml, &too_deep); too_deep) fail(source, "malformed XML: " + deep);
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) {
    std::string desc = doc.ErrorDesc() ? doc.ErrorDesc() : "error";
    while (!desc.empty() && (desc.back() == '.' || desc.back() == '\n')) desc.pop_back();
    std::ostringstream os;
    os << "malformed XML at line " << doc.ErrorRow() << ", column " << doc.ErrorCol() << ": "
       << desc;
    if (const std::string unclosed = findUnclosedElement(xml); !unclosed.empty())
      os << "; " << unclosed;
    fail(source, os.str());
  }
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) fail(source, "no <robot> element");
  std::set<std::string> links;
  std::vector<std::string> links_in_file_order;
  for (auto* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    const std::string name = attr(l, "name");
    if (name.empty()) fail(source, "line " + std::to_string(l->Row()) + ": <link> without a name");
    if (!links.insert(name).second) fail(source, "link '" + name + "' is defined twice");
    links_in_file_order.push_back(name);
  }
  std::map<std::string, std::string> parent_of;  // child link -> joint name
  std::map<std::string, std::string> parent_link;
  std::set<std::string> joints;
  for (auto* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const std::string name = attr(j, "name");
    if (!joints.insert(name).second) fail(source, "joint '" + name + "' is defined twice");
    const auto* p = j->FirstChildElement("parent");
    const auto* c = j->FirstChildElement("child");
    if (!p || !c) fail(source, "joint '" + name + "': missing <parent> or <child>");
    const std::string child = attr(c, "link"), parent = attr(p, "link");
    if (!links.count(child)) fail(source, "joint '" + name + "' <child>: unknown link '" + child + "'");
    if (!links.count(parent))
      fail(source, "joint '" + name + "' <parent>: unknown link '" + parent + "'");
    auto [it, fresh] = parent_of.emplace(child, name);
    if (!fresh)
      fail(source, "joint '" + name + "' closes a kinematic loop: link '" + child +
                       "' is already the child of joint '" + it->second + "'");
    parent_link[child] = parent;
  }
  std::vector<std::string> roots;
  for (const auto& l : links)
    if (!parent_of.count(l)) roots.push_back(l);
  if (roots.empty() && !links_in_file_order.empty()) {
    // Every link has a parent: walking up from any link ends on a cycle. Name a link on it.
    std::set<std::string> seen;
    std::string at = links_in_file_order.front();
    while (seen.insert(at).second) at = parent_link[at];
    fail(source, "link '" + at + "' lies on a kinematic loop (joint '" + parent_of[at] +
                     "'); no link is without a parent, so there is no root link");
  }
  if (roots.size() != 1) {
    std::string list;
    for (const auto& r : roots) list += (list.empty() ? "" : ", ") + r;
    fail(source, roots.empty() ? "no <link> elements"
                               : "expected one root link, found " + std::to_string(roots.size()) +
                                     " (" + list + ")");
  }
  // With one root and one parent per link, a link unreachable from the root sits on a cycle.
  for (const auto& l : links) {
    std::string at = l;
    for (std::size_t steps = 0; at != roots[0]; ++steps) {
      if (steps > links.size())
        fail(source, "link '" + l + "' lies on a kinematic loop (joint '" + parent_of[l] + "')");
      at = parent_link[at];
    }
  }
}

bool finite(const SimTK::Vec3& v) { return std::isfinite(v[0] + v[1] + v[2]); }

SimTK::Transform toTransform(const urdf::Pose& pose, const std::string& source,
                             const std::string& where) {
  const SimTK::Vec3 p(pose.position.x, pose.position.y, pose.position.z);
  const auto& r = pose.rotation;
  if (!finite(p) || !std::isfinite(r.w + r.x + r.y + r.z))
    fail(source, where + " <origin>: xyz or rpy is not a finite number");
  // urdfdom builds the quaternion from rpy with the URDF convention R = Rz(y) Ry(p) Rx(r);
  // Simbody's Quaternion takes w first. (Simbody's BodyRotationSequence reading of rpy is wrong.)
  return SimTK::Transform(SimTK::Rotation(SimTK::Quaternion(r.w, r.x, r.y, r.z)), p);
}

Shape toShape(const urdf::GeometrySharedPtr& g, const urdf::Pose& origin, const std::string& name,
              const std::string& source, const std::string& where) {
  Shape s;
  s.name = name;
  s.X_LS = toTransform(origin, source, where);
  if (!g) fail(source, where + ": missing <geometry>");
  switch (g->type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(*g).dim;
      s.kind = ShapeKind::Box;
      s.size = SimTK::Vec3(b.x, b.y, b.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(*g);
      s.kind = ShapeKind::Cylinder;
      s.size = SimTK::Vec3(c.radius, c.length, 0);
      break;
    }
    case urdf::Geometry::SPHERE:
      s.kind = ShapeKind::Sphere;
      s.size = SimTK::Vec3(static_cast<const urdf::Sphere&>(*g).radius, 0, 0);
      break;
    default:
      fail(source, where + ": only box, cylinder and sphere geometry are supported");
  }
  // Every side a box has, a cylinder's radius and length, a sphere's radius: Simbody's
  // decorations assert on a zero one (fuzz finding: <box size="0.2 0.0 0.3"> aborted).
  const int sides = s.kind == ShapeKind::Box ? 3 : s.kind == ShapeKind::Cylinder ? 2 : 1;
  for (int i = 0; i < sides; ++i)
    if (!std::isfinite(s.size[i]) || !(s.size[i] > 0)) fail(source, where + ": non-positive or non-finite size");
  return s;
}

/// Physical: principal moments non-negative and obeying the triangle inequality.
void checkPhysical(const SimTK::Mat33& I_C_L, const std::string& source, const std::string& where) {
  Eigen::Matrix3d I;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) I(i, j) = 0.5 * (I_C_L(i, j) + I_C_L(j, i));
  const Eigen::Vector3d p = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
  const double tol = 1e-12 + 1e-9 * p.sum();
  for (int i = 0; i < 3; ++i) {
    if (p[i] < -tol) fail(source, where + ": inertia has a negative principal moment");
    if (p[i] > p[(i + 1) % 3] + p[(i + 2) % 3] + tol)
      fail(source, where + ": principal moments violate the triangle inequality");
  }
}

LinkInertial toInertial(const urdf::Inertial& in, const std::string& source,
                        const std::string& link) {
  const std::string where = "link '" + link + "' <inertial>";
  LinkInertial out;
  out.mass = in.mass;
  if (!std::isfinite(in.mass) || in.mass < 0)
    fail(source, where + ": mass " + std::to_string(in.mass) + " is negative or not finite");
  const SimTK::Transform X_LI = toTransform(in.origin, source, where);
  SimTK::Mat33 I_I(in.ixx, in.ixy, in.ixz,  //
                   in.ixy, in.iyy, in.iyz,  //
                   in.ixz, in.iyz, in.izz);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (!std::isfinite(I_I(i, j))) fail(source, where + ": inertia is not finite");
  // Re-express the central inertia from the inertial frame's axes into the link's.
  out.I_C_L = X_LI.R() * I_I * ~X_LI.R();
  out.p_LC = X_LI.p();
  checkPhysical(out.I_C_L, source, where);
  return out;
}

JointKind toKind(int type, const std::string& source, const std::string& joint) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return JointKind::Revolute;
    case urdf::Joint::CONTINUOUS: return JointKind::Continuous;
    case urdf::Joint::PRISMATIC: return JointKind::Prismatic;
    case urdf::Joint::FIXED: return JointKind::Fixed;
    default:
      fail(source, "joint '" + joint + "': type floating/planar is not supported");
  }
}

UrdfJoint toJoint(const urdf::Joint& j, const std::string& source) {
  UrdfJoint out;
  out.name = j.name;
  out.kind = toKind(j.type, source, j.name);
  out.parent = j.parent_link_name;
  out.child = j.child_link_name;
  const std::string where = "joint '" + j.name + "'";
  out.X_PJ = toTransform(j.parent_to_joint_origin_transform, source, where);
  if (out.kind == JointKind::Fixed) return out;
  const SimTK::Vec3 a(j.axis.x, j.axis.y, j.axis.z);
  if (!finite(a) || a.norm() < 1e-9) fail(source, where + " <axis>: zero or non-finite axis");
  out.axis_J = SimTK::UnitVec3(a);
  if (j.limits) {
    const auto& l = *j.limits;
    if (!std::isfinite(l.lower + l.upper + l.velocity + l.effort))
      fail(source, where + " <limit>: a value is not finite");
    if (out.kind != JointKind::Continuous) {
      if (l.lower > l.upper) fail(source, where + " <limit>: lower exceeds upper");
      out.lower = l.lower;
      out.upper = l.upper;
    }
    if (l.velocity > 0) out.velocity = l.velocity;
    if (l.effort > 0) out.effort = l.effort;
  } else if (out.kind != JointKind::Continuous) {
    fail(source, where + ": <limit> is required for revolute and prismatic joints");
  }
  if (j.dynamics) {
    out.damping = j.dynamics->damping;
    out.friction = j.dynamics->friction;
  }
  return out;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

UrdfModel UrdfModel::loadFile(const std::string& path) {
  return loadString(readFile(path), path);
}

UrdfModel UrdfModel::loadString(const std::string& xml, const std::string& source) {
  checkUtf8(xml, source);
  checkTreeStructure(xml, source);
  checkNoPercent(xml, source);
  urdf::ModelInterfaceSharedPtr parsed;
  {
    ScopedCapture capture;
    parsed = urdf::parseURDF(xml);
    // urdfdom may log an error and still return a model (an <inertial> it could not read is
    // kept with mass 0): any logged error rejects the file.
    if (!parsed || !capture.errors().empty()) {
      std::string why =
          capture.errors().empty() ? "urdfdom could not parse the model" : capture.errors();
      for (auto& c : why)
        if (c == '\n') c = ' ';
      fail(source, why);
    }
  }
  UrdfModel m;
  m.name_ = parsed->getName();
  m.source_ = source;
  m.root_ = parsed->getRoot()->name;
  // Keep file order (urdfdom stores maps): walk the XML order via names.
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  for (auto* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
    const auto& l = *parsed->links_.at(attr(e, "name"));
    UrdfLink link;
    link.name = l.name;
    if (l.inertial) {
      link.has_inertial = true;
      link.inertial = toInertial(*l.inertial, source, l.name);
    }
    for (std::size_t i = 0; i < l.visual_array.size(); ++i) {
      const auto& v = *l.visual_array[i];
      Shape s = toShape(v.geometry, v.origin, v.name, source,
                        "link '" + l.name + "' <visual> " + std::to_string(i));
      if (v.material) {
        const auto& c = v.material->color;
        s.rgba = SimTK::Vec4(c.r, c.g, c.b, c.a);
      }
      link.visuals.push_back(s);
    }
    for (std::size_t i = 0; i < l.collision_array.size(); ++i) {
      const auto& c = *l.collision_array[i];
      link.collisions.push_back(toShape(c.geometry, c.origin, c.name, source,
                                        "link '" + l.name + "' <collision> " + std::to_string(i)));
    }
    m.link_index_[link.name] = m.links_.size();
    m.links_.push_back(std::move(link));
  }
  for (auto* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint"))
    m.joints_.push_back(toJoint(*parsed->joints_.at(attr(e, "name")), source));
  return m;
}

UrdfModel UrdfModel::fromParts(const std::string& name, const std::string& source,
                               std::vector<UrdfLink> links, std::vector<UrdfJoint> joints) {
  UrdfModel m;
  m.name_ = name;
  m.source_ = source;
  for (const UrdfLink& l : links) {
    if (!m.link_index_.emplace(l.name, m.link_index_.size()).second)
      fail(source, "link '" + l.name + "' is defined twice");
    const std::string where = "link '" + l.name + "' <inertial>";
    if (!std::isfinite(l.inertial.mass) || l.inertial.mass < 0)
      fail(source, where + ": mass is negative or not finite");
    checkPhysical(l.inertial.I_C_L, source, where);
  }
  std::map<std::string, std::string> parent_of;  // child link -> parent link
  std::set<std::string> joint_names;
  for (const UrdfJoint& j : joints) {
    if (!joint_names.insert(j.name).second) fail(source, "joint '" + j.name + "' is defined twice");
    if (!m.link_index_.count(j.parent) || !m.link_index_.count(j.child))
      fail(source, "joint '" + j.name + "': unknown parent or child link");
    if (!parent_of.emplace(j.child, j.parent).second)
      fail(source, "joint '" + j.name + "' closes a kinematic loop at link '" + j.child + "'");
    if (j.kind != JointKind::Fixed && j.kind != JointKind::Continuous && j.lower > j.upper)
      fail(source, "joint '" + j.name + "' <limit>: lower exceeds upper");
  }
  for (const UrdfLink& l : links)
    if (!parent_of.count(l.name)) {
      if (!m.root_.empty()) fail(source, "expected one root link, found '" + m.root_ + "' and '" + l.name + "'");
      m.root_ = l.name;
    }
  if (m.root_.empty()) fail(source, "no root link");
  for (const UrdfLink& l : links) {  // one root, one parent each: unreachable means a loop
    std::string at = l.name;
    for (std::size_t steps = 0; at != m.root_; ++steps, at = parent_of[at])
      if (steps > links.size()) fail(source, "link '" + l.name + "' lies on a kinematic loop");
  }
  m.links_ = std::move(links);
  m.joints_ = std::move(joints);
  return m;
}

std::vector<const UrdfJoint*> UrdfModel::childJoints(const std::string& link) const {
  std::vector<const UrdfJoint*> out;
  for (const auto& j : joints_)
    if (j.parent == link) out.push_back(&j);
  return out;
}

double UrdfModel::totalMass() const {
  double m = 0;
  for (const auto& l : links_) m += l.inertial.mass;
  return m;
}

}  // namespace duet::multibody
