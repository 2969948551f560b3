// `--config FILE`: a subcommand's options from a TOML file, through Debian's toml++
// (libtomlplusplus-dev), which gives every key and value its line and column.
//
// The file is applied from the callback of `--config`, which CLI11 runs after the command
// line is parsed and before it checks required options: an option the command line gave
// already has results and keeps them (the command line overrides the file); every other
// key gets its option's results and callback exactly as a flag would, so the option's own
// type and checks judge the value. The keys are looked up when the file is read, so where
// `--config` stands among the options does not matter: an option whose callback CLI11
// already ran had no results, and one it reaches later has run its callback here.
#include "serve_config.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <string>
#include <utility>
#include <vector>

#include "diag/diagnostic.h"

namespace chop::tool {

namespace {

struct ConfigFile {
  diag::SourceRef source;
};

// toml++ counts columns in code points; chop's positions are byte offsets.
diag::SourcePos position(const ConfigFile& file, const toml::source_position& where) {
  diag::SourcePos pos{file.source, 0};
  if (!where) return pos;
  std::string_view text = file.source->text();
  std::string_view line = file.source->line_text(where.line);
  std::size_t offset = static_cast<std::size_t>(line.data() - text.data());
  for (uint32_t column = 1; column < where.column && offset < text.size(); ++column) {
    ++offset;  // past the lead byte, then past its continuation bytes
    while (offset < text.size() && (static_cast<unsigned char>(text[offset]) & 0xC0) == 0x80) ++offset;
  }
  pos.offset = static_cast<uint32_t>(offset);
  return pos;
}

[[noreturn]] void fail_at(const ConfigFile& file, const toml::source_region& where, std::string message) {
  diag::fail(position(file, where.begin), std::move(message));
}

// The key of an option: its first long name, or a positional argument's name.
std::string key_of(const CLI::Option& option) {
  if (!option.get_lnames().empty()) return option.get_lnames().front();
  if (option.get_positional()) return option.get_name();
  return "";
}

bool is_key(const CLI::App& command, const CLI::Option& option) {
  return option.get_configurable() && &option != command.get_help_ptr() && &option != command.get_help_all_ptr() &&
         !key_of(option).empty();
}

CLI::Option* option_of_key(CLI::App& command, const std::string& key) {
  for (CLI::Option* option : command.get_options())
    if (is_key(command, *option) && key_of(*option) == key) return option;
  return nullptr;
}

std::string key_list(const CLI::App& command) {
  std::string list;
  for (const CLI::Option* option : command.get_options()) {
    if (!is_key(command, *option)) continue;
    if (!list.empty()) list += ", ";
    list += key_of(*option);
  }
  return list;
}

std::string type_of(const toml::node& value) {
  switch (value.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a floating-point number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a date or time";
  }
}

// What an option takes, from the type name CLI11 gives it ("INT", "UINT", "FLOAT",
// "TEXT", each maybe followed by its checks, as "TEXT:{table,optimal}").
enum class Want { BOOLEAN, INTEGER, NUMBER, STRING, ANY_SCALAR };

Want want_of(const CLI::Option& option) {
  if (option.get_expected_min() == 0) return Want::BOOLEAN;  // a flag
  std::string type = option.get_type_name();
  if (type.rfind("INT", 0) == 0 || type.rfind("UINT", 0) == 0) return Want::INTEGER;
  if (type.rfind("FLOAT", 0) == 0) return Want::NUMBER;
  if (type.rfind("TEXT", 0) == 0) return Want::STRING;
  return Want::ANY_SCALAR;
}

const char* name_of(Want want) {
  switch (want) {
    case Want::BOOLEAN: return "a boolean (true or false)";
    case Want::INTEGER: return "an integer";
    case Want::NUMBER: return "a number";
    case Want::STRING: return "a string";
    default: return "a string, a number or a boolean";
  }
}

bool fits(Want want, const toml::node& value) {
  switch (want) {
    case Want::BOOLEAN: return value.is_boolean();
    case Want::INTEGER: return value.is_integer();
    case Want::NUMBER: return value.is_number();
    case Want::STRING: return value.is_string();
    default: return value.is_string() || value.is_number() || value.is_boolean();
  }
}

// The text the command line would carry for one scalar value.
std::string text_of(const toml::node& value) {
  if (auto s = value.as_string()) return s->get();
  if (auto i = value.as_integer()) return std::to_string(i->get());
  if (auto f = value.as_floating_point()) return fmt::format("{}", f->get());
  return value.as_boolean()->get() ? "true" : "false";
}

// The values of one key, as the command line's words: an array for an option that takes
// several (--plugin a --plugin b), one value otherwise.
std::vector<std::string> words_of(const ConfigFile& file, const std::string& key, const CLI::Option& option, const toml::node& value) {
  Want want = want_of(option);
  bool several = option.get_items_expected_max() > 1;
  std::vector<const toml::node*> items;
  if (auto array = value.as_array(); array && several) {
    for (const toml::node& item : *array) items.push_back(&item);
  } else {
    items.push_back(&value);
  }
  std::vector<std::string> words;
  for (const toml::node* item : items) {
    if (!fits(want, *item)) {
      std::string expected = name_of(want);
      if (several && item == &value) expected += " or an array of them";
      fail_at(file, item->source(), fmt::format("expected {} for '{}', found {}", expected, key, type_of(*item)));
    }
    words.push_back(text_of(*item));
  }
  return words;
}

void apply_key(const ConfigFile& file, CLI::Option& option, const std::string& key, const toml::node& value) {
  std::vector<std::string> words = words_of(file, key, option, value);
  if (option.count() > 0) return;  // given on the command line, which overrides the file
  try {
    if (option.get_expected_min() == 0) {
      option.add_result(option.get_flag_value(key, words.front()));
    } else {
      option.add_result(words);
    }
    option.run_callback();
  } catch (const CLI::ParseError& e) {
    fail_at(file, value.source(), fmt::format("bad value for '{}': {}", key, e.what()));
  }
}

void apply_config_file(CLI::App& command, const std::string& path) {
  ConfigFile file{diag::load_source_file(path)};
  toml::table table;
  try {
    table = toml::parse(file.source->text(), path);
  } catch (const toml::parse_error& e) {
    fail_at(file, e.source(), std::string(e.description()));
  }
  for (auto&& [key, value] : table) {
    std::string name(key.str());
    CLI::Option* option = option_of_key(command, name);
    if (!option)
      fail_at(file, key.source(),
              fmt::format("expected an option of 'chop {}' ({}), found key '{}'", command.get_name(), key_list(command), name));
    apply_key(file, *option, name, value);
  }
}

}  // namespace

Command with_config_option(Command command, std::string name) {
  auto add = std::move(command.add);
  command.add = [add, name](CLI::App& app) {
    add(app);
    add_config_option(*app.get_subcommand(name));
  };
  return command;
}

CLI::Option* add_config_option(CLI::App& command) {
  CLI::App* app = &command;
  return command
      .add_option_function<std::string>(
          "--config", [app](const std::string& path) { apply_config_file(*app, path); },
          "TOML file whose keys are these options without their dashes (port = 8080, domain = \"FILE\", "
          "plugin = [\"a.so\"]); an option on the command line overrides its key")
      ->configurable(false);
}

}  // namespace chop::tool
