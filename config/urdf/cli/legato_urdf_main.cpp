// legato-urdf: a robot's `robot:` section from its URDF (docs/new_robot.md).
//
//   legato-urdf ROBOT.urdf --tree
//   legato-urdf ROBOT.urdf --base LINK --leg NAME=FOOT_LINK [--leg ...] [--imu LINK]
//               [--contact auto|point|flat] [-o robot.yaml]
//
// Exit codes: 0 written, 1 usage, 2 the URDF cannot be imported (the message names the link or
// joint), 4 the output cannot be written.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "legato/urdf/urdf_import.hpp"

namespace {

namespace ui = legato::urdf_import;

constexpr int kUsage = 1;
constexpr int kUrdfError = 2;
constexpr int kOutputError = 4;

void usage(std::ostream& out) {
  out << "usage: legato-urdf ROBOT.urdf --tree\n"
         "       legato-urdf ROBOT.urdf --base LINK --leg NAME=FOOT_LINK [--leg ...]\n"
         "                   [--imu LINK] [--contact auto|point|flat] [-o robot.yaml]\n"
         "Writes legato's robot: section (YAML) for the legs from the base link to each foot\n"
         "link. --tree lists the links and joints to choose them from. A xacro file is expanded\n"
         "first with legato-xacro. --contact: auto takes a foot link's collision sphere as a\n"
         "point foot with its radius and a box as a flat sole; point and flat force one kind.\n";
}

bool read_file(const std::string& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  text = s.str();
  return static_cast<bool>(in) || in.eof();
}

struct Options {
  std::string urdf;
  std::string out;
  bool tree = false;
  ui::ImportRequest request;
  ui::FootContact contact = ui::FootContact::kAuto;
};

/// Parses argv; returns false (after saying why) on a usage error.
bool parse(int argc, char** argv, Options& o) {
  std::vector<std::string_view> args(argv + 1, argv + argc);
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    auto value = [&](std::string& dst) {
      if (i + 1 >= args.size()) {
        std::cerr << "legato-urdf: " << a << " needs a value\n";
        return false;
      }
      dst = std::string(args[++i]);
      return true;
    };
    std::string v;
    if (a == "--help" || a == "-h") {
      usage(std::cout);
      std::exit(0);
    } else if (a == "--tree") {
      o.tree = true;
    } else if (a == "--base") {
      if (!value(o.request.base_link)) return false;
    } else if (a == "--imu") {
      if (!value(o.request.imu_link)) return false;
    } else if (a == "-o" || a == "--out") {
      if (!value(o.out)) return false;
    } else if (a == "--leg") {
      if (!value(v)) return false;
      const auto eq = v.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == v.size()) {
        std::cerr << "legato-urdf: --leg takes NAME=FOOT_LINK (got '" << v << "')\n";
        return false;
      }
      o.request.legs.push_back({v.substr(0, eq), v.substr(eq + 1), ui::FootContact::kAuto});
    } else if (a == "--contact") {
      if (!value(v)) return false;
      if (v == "auto") {
        o.contact = ui::FootContact::kAuto;
      } else if (v == "point") {
        o.contact = ui::FootContact::kPoint;
      } else if (v == "flat") {
        o.contact = ui::FootContact::kFlat;
      } else {
        std::cerr << "legato-urdf: --contact is auto, point or flat (got '" << v << "')\n";
        return false;
      }
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "legato-urdf: unknown option " << a << "\n";
      return false;
    } else if (o.urdf.empty()) {
      o.urdf = std::string(a);
    } else {
      std::cerr << "legato-urdf: one URDF only (got '" << o.urdf << "' and '" << a << "')\n";
      return false;
    }
  }
  for (auto& leg : o.request.legs) leg.contact = o.contact;
  if (o.urdf.empty()) {
    std::cerr << "legato-urdf: no URDF given\n";
    return false;
  }
  if (!o.tree && (o.request.base_link.empty() || o.request.legs.empty())) {
    std::cerr << "legato-urdf: give --base and at least one --leg (or --tree to list the links)\n";
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse(argc, argv, o)) {
    usage(std::cerr);
    return kUsage;
  }
  std::string xml;
  if (!read_file(o.urdf, xml)) {
    std::cerr << "legato-urdf: cannot read " << o.urdf << "\n";
    return kUrdfError;
  }
  if (xml.find("xmlns:xacro") != std::string::npos || xml.find("<xacro:") != std::string::npos) {
    std::cerr << "legato-urdf: " << o.urdf << " is a xacro file: expand it first (legato-xacro "
              << o.urdf << " -o robot.urdf)\n";
    return kUrdfError;
  }
  try {
    if (o.tree) {
      std::cout << ui::describe_urdf_tree(xml, o.urdf);
      return 0;
    }
    const ui::ImportedRobot robot = ui::import_urdf(xml, o.request, o.urdf);
    const std::string yaml = ui::robot_section_yaml(robot, o.urdf);
    if (o.out.empty()) {
      std::cout << yaml;
    } else {
      std::ofstream out(o.out, std::ios::binary | std::ios::trunc);
      out << yaml;
      out.close();
      if (!out) {
        std::cerr << "legato-urdf: cannot write " << o.out << "\n";
        return kOutputError;
      }
      std::cerr << "legato-urdf: wrote " << o.out << " (" << robot.legs.size() << " legs)\n";
    }
    for (const std::string& note : robot.notes) std::cerr << "  " << note << "\n";
  } catch (const ui::UrdfError& e) {
    std::cerr << "legato-urdf: " << e.what() << "\n";
    return kUrdfError;
  }
  return 0;
}
