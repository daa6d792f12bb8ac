#include "urdf_parse.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <map>
#include <mutex>
#include <string>

#include "legato/urdf/urdf_import.hpp"

namespace legato::urdf_import::detail {
namespace {

/// Keeps urdfdom's warnings and errors instead of printing them.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_WARN) return;
    if (!messages.empty()) messages += "; ";
    messages += text;
  }
  std::string messages;
};

std::mutex& parser_mutex() {
  static std::mutex m;  // console_bridge's handler is process-wide
  return m;
}

}  // namespace

urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& xml, std::string_view source) {
  const std::lock_guard<std::mutex> lock(parser_mutex());
  CollectingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  console_bridge::restorePreviousOutputHandler();
  if (!model) {
    throw UrdfError(std::string(source) + ": not a URDF that urdfdom can read" +
                    (handler.messages.empty() ? std::string() : ": " + handler.messages));
  }
  // urdfdom keeps the last of two joints that name the same child link: a loop it does not see.
  std::map<std::string, std::string> parent_joint_of;
  for (const auto& [name, joint] : model->joints_) {
    auto [it, fresh] = parent_joint_of.emplace(joint->child_link_name, name);
    if (!fresh) {
      throw UrdfError(std::string(source) + ": link '" + joint->child_link_name +
                      "' is the child of two joints ('" + it->second + "' and '" + name +
                      "'): a kinematic loop; legato's legs are the chains of a tree");
    }
  }
  return model;
}

}  // namespace legato::urdf_import::detail
