#pragma once
// The `link:` section: the perception link (LinkConfig, docs/config.md). Optional; without it, or
// with `enabled: false`, legato runs without corrections from the perception computer.
// Private to legato_config.
#include <string>

#include "legato/link/link_config.hpp"
#include "yaml_reader.hpp"

namespace legato::config::detail {

/// The optional `link:` map of `top` (legato's and legato-perception's config files take the same
/// section). `config_file` resolves a relative key_file against the config's own folder.
link::LinkConfig read_link_section(const MapReader& top, const std::string& config_file);

}  // namespace legato::config::detail
