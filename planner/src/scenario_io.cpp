#include "cliffhop/planner/scenario_io.hpp"

#include <fstream>
#include <sstream>

#include "cliffhop/planner/field_io.hpp"

namespace cliffhop::planner {
namespace {

// Line of the node at a dotted key path ("robot.mass_kg"), or of the deepest parent found.
int lineOfKey(const YAML::Node& root, const std::string& dotted) {
  YAML::Node node = root;
  int line = 0;
  std::string rest = dotted;
  while (!rest.empty() && node.IsMap()) {
    const auto dot = rest.find('.');
    const std::string head = rest.substr(0, dot);
    rest = dot == std::string::npos ? "" : rest.substr(dot + 1);
    YAML::Node next;
    bool found = false;
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (it->first.Scalar() == head) {
        line = detail::lineOf(it->first);
        next = it->second;
        found = true;
        break;
      }
    }
    if (!found) break;
    node = next;
  }
  return line;
}

Scenario fromNode(const YAML::Node& root, const std::string& source) {
  Scenario s;
  if (root.IsNull()) {
    s.resolve();
    return s;
  }
  if (!root.IsMap()) {
    throw InputError("a scenario must be a mapping of keys (name, body, robot, ...), got " +
                         detail::describeNode(root),
                     "", source, detail::lineOf(root));
  }
  detail::YamlReader reader(root, "", source);
  Scenario::describe(s, reader);
  reader.rejectUnknownKeys();
  try {
    s.resolve();
  } catch (const InputError& e) {
    throw e.locatedIn(source, lineOfKey(root, e.key()));
  }
  return s;
}

}  // namespace

Scenario parseScenario(std::string_view yaml, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    throw InputError("is not valid YAML: " + e.msg, "", source,
                     e.mark.line >= 0 ? e.mark.line + 1 : 0);
  }
  return fromNode(root, source);
}

Scenario loadScenario(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError("no such scenario file", "", name);
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError("is a directory, not a scenario file", "", name);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot be opened for reading", "", name);
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError("could not be read", "", name);
  return parseScenario(text.str(), name);
}

nlohmann::ordered_json toJson(const Scenario& scenario) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  detail::JsonWriter w(out);
  Scenario::describe(scenario, w);
  return out;
}

std::string toYaml(const Scenario& scenario) {
  YAML::Emitter out;
  out.SetIndent(2);
  out << YAML::Comment("cliffhop scenario; units are in the key names, SI unless stated")
      << YAML::BeginMap;
  detail::YamlWriter w(out);
  Scenario::describe(scenario, w);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::vector<ParameterRow> parameterTable(const Scenario& scenario) {
  std::vector<ParameterRow> rows;
  detail::TableWriter<ParameterRow> w(rows, "");
  Scenario::describe(scenario, w);
  return rows;
}

Scenario Scenario::fromFile(const std::filesystem::path& path) { return loadScenario(path); }

}  // namespace cliffhop::planner
