#pragma once
// urdfdom's parser with its console messages caught: a URDF it refuses becomes a UrdfError that
// says what urdfdom said (the link or joint it stopped at), not a bare "failed".
#include <urdf_model/model.h>
#include <urdf_world/types.h>

#include <string>
#include <string_view>

namespace legato::urdf_import::detail {

/// Parses the URDF text; throws UrdfError with urdfdom's own messages when it cannot.
urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& xml, std::string_view source);

}  // namespace legato::urdf_import::detail
