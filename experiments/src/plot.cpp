#include "duet/experiments/plot.h"

#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "duet/input_error.h"

namespace duet::experiments {

namespace fs = std::filesystem;

namespace {

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') cur += '"', ++i;
      else if (c == '"') quoted = false;
      else cur += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(cur), cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : int(it - header.begin());
  }
};

Csv readCsv(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open file");
  Csv csv;
  std::string line;
  if (!std::getline(in, line)) throw InputError(path.string() + ": empty file");
  csv.header = splitCsvLine(line);
  while (std::getline(in, line))
    if (!line.empty()) csv.rows.push_back(splitCsvLine(line));
  return csv;
}

/// gnuplot single-quoted string.
std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string tmpName(const std::string& png) { return "." + png + ".tmp"; }

std::string preamble(const fs::path& dir, const std::string& png, int w, int h) {
  return "set terminal pngcairo size " + std::to_string(w) + "," + std::to_string(h) +
         " font 'sans,10'\nset output " + quote((dir / tmpName(png)).string()) + "\n";
}

}  // namespace

PlotKind detectPlotKind(const std::string& dir) {
  const fs::path d(dir);
  if (!fs::is_directory(d)) throw InputError("DIR: '" + dir + "' is not a directory");
  if (fs::exists(d / "signals.csv")) return PlotKind::Protocol;
  if (fs::exists(d / "sweep.csv") && fs::exists(d / "sweep.json")) return PlotKind::Sweep;
  if (fs::exists(d / "timeseries.csv")) return PlotKind::Trial;
  throw InputError("DIR: '" + dir + "' holds no trial (timeseries.csv), sweep (sweep.csv) or protocol (signals.csv)");
}

PlotScript trialPlotScript(const std::string& dir) {
  const fs::path d(dir), ts = d / "timeseries.csv";
  const Csv head = [&] {
    std::ifstream in(ts);
    if (!in) throw InputError(ts.string() + ": cannot open file");
    std::string line;
    std::getline(in, line);
    Csv c;
    c.header = splitCsvLine(line);
    return c;
  }();
  auto need = [&](const std::string& c) {
    if (head.column(c) < 0) throw InputError(ts.string() + ": no column '" + c + "'");
    return "'" + c + "'";
  };
  need("t");
  const std::string file = quote(ts.string());
  PlotScript s;
  std::ostringstream g;
  g << "set datafile separator ','\nset grid\nset key outside right\n";
  // HD: hand positions (base frame), one panel per axis.
  g << preamble(d, "hand_positions.png", 1000, 900)
    << "set multiplot layout 3,1 title 'Robot hand positions, base frame (HD)'\n";
  const char* axis_name[3] = {"X forward", "Y left", "Z up"};
  for (int a = 0; a < 3; ++a) {
    const std::string c(1, char('x' + a));
    g << "set ylabel '" << axis_name[a] << " (m)'\n" << (a == 2 ? "set xlabel 't (s)'\n" : "unset xlabel\n")
      << "plot " << file << " using 't':" << need("left_hand_" + c) << " with lines lw 1.5 title 'left', '' using 't':"
      << need("right_hand_" + c) << " with lines lw 1.5 title 'right'\n";
  }
  g << "unset multiplot\nunset xlabel\n";
  s.outputs.push_back("hand_positions.png");
  // HW: hand forces (wrist F/T, what the partner exerts; base frame).
  g << preamble(d, "hand_forces.png", 1000, 900)
    << "set multiplot layout 3,1 title 'Robot wrist forces, base frame (HW)'\n";
  for (int a = 0; a < 3; ++a) {
    const std::string c(1, char('x' + a));
    g << "set ylabel 'F" << c << " (N)'\n" << (a == 2 ? "set xlabel 't (s)'\n" : "unset xlabel\n")
      << "plot " << file << " using 't':" << need("left_ft_f" + c) << " with lines lw 1.5 title 'left', '' using 't':"
      << need("right_ft_f" + c) << " with lines lw 1.5 title 'right'\n";
  }
  g << "unset multiplot\nunset xlabel\n";
  s.outputs.push_back("hand_forces.png");
  // TR: torso yaw and pitch.
  g << preamble(d, "torso.png", 1000, 600)
    << "set multiplot layout 2,1 title 'Torso joints (TR)'\n"
    << "set ylabel 'yaw (rad)'\nunset xlabel\nplot " << file << " using 't':" << need("torso_yaw")
    << " with lines lw 1.5 title 'yaw'\n"
    << "set ylabel 'pitch (rad)'\nset xlabel 't (s)'\nplot " << file << " using 't':" << need("torso_pitch")
    << " with lines lw 1.5 title 'pitch'\nunset multiplot\n";
  s.outputs.push_back("torso.png");
  s.text = g.str();
  return s;
}

PlotScript sweepPlotScript(const std::string& dir) {
  const fs::path d(dir);
  nlohmann::json def;
  try {
    std::ifstream in(d / "sweep.json");
    def = nlohmann::json::parse(in);
  } catch (const std::exception&) {
    throw InputError((d / "sweep.json").string() + ": not a sweep definition");
  }
  const Csv csv = readCsv(d / "sweep.csv");
  std::vector<std::string> keys;
  for (const auto& a : def.at("grid")) keys.push_back(a.at("key"));
  for (const auto& k : keys)
    if (csv.column(k) < 0) throw InputError((d / "sweep.csv").string() + ": no column '" + k + "'");
  const std::vector<std::pair<std::string, std::string>> metrics = {
      {"peak_force_N", "peak hand force (N)"},
      {"comfort_proxy", "comfort proxy"},
      {"confidence_proxy", "confidence proxy"},
      {"cue.haptic_displacement.magnitude", "cue hand displacement (m)"},
      {"robot_hand_jerk_rms_m_s3", "robot hand jerk RMS (m/s^3)"}};
  PlotScript s;
  std::ostringstream g;
  g << "set grid\nset datafile missing 'NaN'\n";
  const std::string signals = def.value("signals", std::string());
  for (const auto& [metric, label] : metrics) {
    const int mc = csv.column(metric);
    if (mc < 0) continue;
    // A metric absent at every point (the follower's, in a sweep without it) has nothing to plot.
    if (std::all_of(csv.rows.begin(), csv.rows.end(), [mc](const auto& r) { return r[std::size_t(mc)].empty(); }))
      continue;
    // (A copy, not the binding itself: C++17 lambdas cannot capture structured bindings, which
    // clang enforces; the fuzz build compiles this file with clang.)
    const std::string safe = [name = metric] {
      std::string n = name;
      std::replace(n.begin(), n.end(), '.', '_');
      return n;
    }();
    // The data as gnuplot reads it: one row per point, NaN where a point is missing or empty.
    std::ostringstream data;
    if (keys.size() >= 2) {
      const int xc = csv.column(keys[0]), yc = csv.column(keys[1]);
      std::map<std::pair<std::string, std::string>, std::string> value;
      for (const auto& r : csv.rows) value[{r[std::size_t(xc)], r[std::size_t(yc)]}] = r[std::size_t(mc)];
      const auto& xs = def.at("grid")[0].at("values");
      const auto& ys = def.at("grid")[1].at("values");
      for (const auto& x : xs) {
        for (const auto& y : ys) {
          const auto it = value.find({x.get<std::string>(), y.get<std::string>()});
          data << x.get<std::string>() << " " << y.get<std::string>() << " "
               << (it == value.end() || it->second.empty() ? "NaN" : it->second) << "\n";
        }
        data << "\n";
      }
      g << preamble(d, "heatmap_" + safe + ".png", 800, 650) << "set view map\nset xlabel " << quote(keys[0])
        << "\nset ylabel " << quote(keys[1]) << "\nset cblabel " << quote(label) << "\nset title "
        << quote(label + " over the sweep (" + signals + ")") << "\nunset key\n"
        << "plot '-' using 1:2:3 with image\n" << data.str() << "e\n";
      s.outputs.push_back("heatmap_" + safe + ".png");
    } else {
      const int xc = csv.column(keys[0]);
      for (const auto& r : csv.rows)
        data << r[std::size_t(xc)] << " " << (r[std::size_t(mc)].empty() ? "NaN" : r[std::size_t(mc)]) << "\n";
      g << preamble(d, "sweep_" + safe + ".png", 800, 500) << "set xlabel " << quote(keys[0]) << "\nset ylabel "
        << quote(label) << "\nunset key\nplot '-' using 1:2 with linespoints lw 1.5 pt 7\n" << data.str() << "e\n";
      s.outputs.push_back("sweep_" + safe + ".png");
    }
  }
  s.text = g.str();
  return s;
}

PlotScript protocolPlotScript(const std::string& dir) {
  const fs::path d(dir);
  const Csv csv = readCsv(d / "signals.csv");
  for (const char* c : {"signals", "comfort_mean", "comfort_sd", "confidence_mean", "confidence_sd", "P"})
    if (csv.column(c) < 0) throw InputError((d / "signals.csv").string() + ": no column '" + c + "'");
  std::ostringstream data;
  for (const auto& r : csv.rows) {
    for (const char* c : {"comfort_mean", "comfort_sd", "confidence_mean", "confidence_sd", "P"})
      data << r[std::size_t(csv.column(c))] << " ";
    data << "\"" << r[std::size_t(csv.column("signals"))] << "\"\n";
  }
  PlotScript s;
  std::ostringstream g;
  g << preamble(d, "protocol.png", 1100, 900)
    << "set style fill solid 0.6 border -1\nset boxwidth 0.6\nset grid ytics\nunset key\n"
    << "set xtics rotate by -30\n$d << EOD\n" << data.str() << "EOD\n"
    << "set multiplot layout 3,1 title 'Protocol: per signal (mean and SD over participants)'\n"
    << "set yrange [0:1]\nset ylabel 'comfort proxy'\n"
    << "plot $d using 0:1:2:xtic(6) with boxerrorbars lc rgb '#4C72B0'\n"
    << "set ylabel 'confidence proxy'\nplot $d using 0:3:4:xtic(6) with boxerrorbars lc rgb '#55A868'\n"
    << "set yrange [1:5]\nset ylabel 'preference P'\nplot $d using 0:5:xtic(6) with boxes lc rgb '#C44E52'\n"
    << "unset multiplot\n";
  s.outputs.push_back("protocol.png");
  s.text = g.str();
  return s;
}

std::vector<std::string> plotDirectory(const std::string& dir, const std::string& gnuplot) {
  const PlotKind kind = detectPlotKind(dir);
  const PlotScript s = kind == PlotKind::Trial   ? trialPlotScript(dir)
                       : kind == PlotKind::Sweep ? sweepPlotScript(dir)
                                                 : protocolPlotScript(dir);
  const fs::path d(dir);
  if (access(d.c_str(), W_OK) != 0) throw InputError("DIR: '" + dir + "' is not writable");
  const fs::path script = d / ".plot.gp";
  {
    std::ofstream out(script);
    out << s.text;
    if (!out.flush()) throw InputError("DIR: cannot write '" + script.string() + "'");
  }
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    execlp(gnuplot.c_str(), gnuplot.c_str(), script.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int ws = 0;
  waitpid(pid, &ws, 0);
  std::error_code ec;
  fs::remove(script, ec);
  const int code = WIFEXITED(ws) ? WEXITSTATUS(ws) : -1;
  if (code != 0) {
    for (const auto& png : s.outputs) fs::remove(d / tmpName(png), ec);
    if (code == 127) throw std::runtime_error(gnuplot + " not found (Debian: apt-get install gnuplot-nox)");
    throw std::runtime_error(gnuplot + " failed (exit " + std::to_string(code) + ")");
  }
  std::vector<std::string> written;
  for (const auto& png : s.outputs) {
    fs::rename(d / tmpName(png), d / png);
    written.push_back((d / png).string());
  }
  return written;
}

}  // namespace duet::experiments
