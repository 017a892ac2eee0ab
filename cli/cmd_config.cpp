// duet config: every configuration key with its default, unit, range and meaning.
#include <iostream>
#include <memory>

#include "command.h"
#include "duet/experiments/config.h"

namespace duet::cli {

void addConfigCommand(CLI::App& app, CommandList& list) {
  auto* cmd = app.add_subcommand("config", "list every configuration key: default, unit, range, meaning");
  auto format = std::make_shared<experiments::ConfigListFormat>(experiments::ConfigListFormat::Text);
  auto* json = cmd->add_flag_callback(
      "--json", [format] { *format = experiments::ConfigListFormat::Json; },
      "as a JSON array of {key, default, unit, range or choices, meaning}");
  auto* yaml = cmd->add_flag_callback(
      "--yaml", [format] { *format = experiments::ConfigListFormat::Yaml; },
      "as a commented YAML template of the defaults, for --config");
  auto* markdown = cmd->add_flag_callback(
      "--markdown", [format] { *format = experiments::ConfigListFormat::Markdown; },
      "as docs/configuration.md");
  json->excludes(yaml)->excludes(markdown);
  yaml->excludes(markdown);
  list.push_back({cmd, [format] {
                    experiments::writeConfigKeys(std::cout, *format);
                    return 0;
                  }});
}

}  // namespace duet::cli
