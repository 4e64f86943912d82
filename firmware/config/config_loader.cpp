#include "firmware/config/config_loader.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "core/common/strings.hpp"
#include "firmware/config/config_schema.hpp"

namespace firmware::config {

using core::fail;
using core::strprintf;

namespace {

bool parse_integer(const std::string& s, std::int64_t& out) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  out = std::strtoll(s.c_str(), &end, 10);
  return *end == '\0' && errno == 0;
}

bool parse_double(const std::string& s, double& out) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return *end == '\0' && errno == 0 && std::isfinite(out);
}

bool one_of(std::string_view choices, std::string_view v) {
  while (!choices.empty()) {
    const size_t bar = choices.find('|');
    if (choices.substr(0, bar) == v) return true;
    if (bar == std::string_view::npos) break;
    choices.remove_prefix(bar + 1);
  }
  return false;
}

// "HH:MM" -> minutes of the day (0 .. 1440), or -1.
int parse_hhmm(std::string_view s) {
  if (s.size() != 5 || s[2] != ':') return -1;
  for (size_t i : {0, 1, 3, 4})
    if (s[i] < '0' || s[i] > '9') return -1;
  const int h = (s[0] - '0') * 10 + (s[1] - '0'), m = (s[3] - '0') * 10 + (s[4] - '0');
  if (h > 24 || m > 59 || (h == 24 && m != 0)) return -1;
  return h * 60 + m;
}

bool parse_window(std::string_view s, int& start, int& end) {
  if (s.size() != 11 || s[5] != '-') return false;
  start = parse_hhmm(s.substr(0, 5));
  end = parse_hhmm(s.substr(6));
  return start >= 0 && end >= 0 && start != end;
}

// `where` is "file:line: " or "" ; the message always names the field and what is allowed.
ConfigStatus assign(const FieldSpec& f, const std::string& value, const std::string& where, Config* c) {
  const auto bad = [&](ConfigError code, const char* what) -> ConfigStatus {
    return fail(code, strprintf("%s[%s] %s = '%s': %s (allowed: %s)", where.c_str(), f.section, f.key,
                                value.c_str(), what, allowed(f).c_str()));
  };
  switch (f.kind) {
    case FieldKind::Integer: {
      std::int64_t v = 0;
      if (!parse_integer(value, v)) return bad(ConfigError::BadValue, "not an integer");
      if (v < f.min || v > f.max || (f.choices && !one_of(f.choices, value)))
        return bad(ConfigError::OutOfRange, "out of range");
      if (c) std::get<std::int64_t& (*)(Config&)>(f.target)(*c) = v;
      return {};
    }
    case FieldKind::Real: {
      double v = 0;
      if (!parse_double(value, v)) return bad(ConfigError::BadValue, "not a number");
      if (v < f.min || v > f.max) return bad(ConfigError::OutOfRange, "out of range");
      if (c) std::get<double& (*)(Config&)>(f.target)(*c) = v;
      return {};
    }
    case FieldKind::Text:
      if (value.size() < f.min || value.size() > f.max) return bad(ConfigError::OutOfRange, "wrong length");
      break;
    case FieldKind::Name:
      if (value.size() < f.min || value.size() > f.max) return bad(ConfigError::OutOfRange, "wrong length");
      if (value.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_.") != std::string::npos)
        return bad(ConfigError::BadValue, "a character that is not allowed");
      break;
    case FieldKind::Choice:
      if (!one_of(f.choices, value)) return bad(ConfigError::OutOfRange, "not a known choice");
      break;
    case FieldKind::Window: {
      int start = 0, end = 0;
      if (!parse_window(value, start, end)) return bad(ConfigError::BadValue, "not a time window");
      if (c) c->uplink.window_start_min = start, c->uplink.window_end_min = end;
      break;
    }
  }
  if (c) std::get<std::string& (*)(Config&)>(f.target)(*c) = value;
  return {};
}

std::string where(const IniDocument& d, const IniDocument::Entry& e) {
  return strprintf("%s:%d: ", d.file().c_str(), e.line);
}

ConfigStatus check_known(const IniDocument& d) {
  const auto& entries = d.entries();
  for (size_t i = 0; i < entries.size(); ++i) {
    const auto& e = entries[i];
    if ((e.section == kPointSection && e.key == kPointKey) || (e.section == kLvdtSection && e.key == kLvdtChannelKey))
      continue;
    if (find_field(e.section, e.key)) {
      // Within one file a field is set once: a second line is a leftover or a paste error, and
      // which one counts would be a guess (a later file overriding an earlier one is intended).
      for (size_t j = 0; j < i; ++j)
        if (entries[j].section == e.section && entries[j].key == e.key)
          return fail(ConfigError::Duplicate,
                      strprintf("%s[%s] %s is set twice in this file (first at line %d; only [%s] %s and [%s] %s repeat)",
                                where(d, e).c_str(), e.section.c_str(), e.key.c_str(), entries[j].line,
                                kPointSection, kPointKey, kLvdtSection, kLvdtChannelKey));
      continue;
    }
    std::string known;
    for (const auto& f : schema())
      if (e.section == f.section) known += (known.empty() ? "" : ", ") + std::string(f.key);
    if (e.section == kPointSection) known += std::string(", ") + kPointKey;
    if (e.section == kLvdtSection) known += std::string(", ") + kLvdtChannelKey;
    if (known.empty()) {
      std::string sections;
      for (const auto& f : schema())
        if (sections.find(std::string("[") + f.section + "]") == std::string::npos)
          sections += (sections.empty() ? "" : " ") + std::string("[") + f.section + "]";
      return fail(ConfigError::UnknownKey, strprintf("%sunknown section [%s] (known: %s)", where(d, e).c_str(),
                                                     e.section.c_str(), sections.c_str()));
    }
    return fail(ConfigError::UnknownKey, strprintf("%sunknown key [%s] %s (known in [%s]: %s)", where(d, e).c_str(),
                                                   e.section.c_str(), e.key.c_str(), e.section.c_str(),
                                                   known.c_str()));
  }
  return {};
}

// The words of a value, split at blanks and tabs.
std::vector<std::string> words(const std::string& v) {
  std::vector<std::string> parts;
  size_t pos = 0;
  while (pos < v.size()) {
    while (pos < v.size() && (v[pos] == ' ' || v[pos] == '\t')) ++pos;
    size_t end = pos;
    while (end < v.size() && v[end] != ' ' && v[end] != '\t') ++end;
    if (end > pos) parts.push_back(v.substr(pos, end - pos));
    pos = end;
  }
  return parts;
}

// "NAME X Y H" with a unique name of 1..16 characters and finite coordinates.
ConfigStatus parse_point(const IniDocument& d, const IniDocument::Entry& e, Config& c) {
  const auto bad = [&](const char* what) -> ConfigStatus {
    return fail(ConfigError::BadValue, strprintf("%s[station] point = '%s': %s (allowed: NAME X Y H, name of 1 .. 16 "
                                                 "characters, coordinates in metres)",
                                                 where(d, e).c_str(), e.value.c_str(), what));
  };
  const std::vector<std::string> parts = words(e.value);
  if (parts.size() != 4) return bad("expected 4 fields");
  if (parts[0].size() > 16) return bad("name too long");
  ControlPoint p{parts[0]};
  if (!parse_double(parts[1], p.x) || !parse_double(parts[2], p.y) || !parse_double(parts[3], p.h))
    return bad("a coordinate is not a number");
  for (const auto& q : c.control_points)
    if (q.name == p.name) return bad("duplicate name");
  if (c.control_points.size() >= kMaxControlPoints)
    return fail(ConfigError::OutOfRange, strprintf("%s[station] point: more than %zu control points",
                                                   where(d, e).c_str(), kMaxControlPoints));
  c.control_points.push_back(std::move(p));
  return {};
}

// "ID key=value ..." with a unique id of 1..15 characters; the keys are the [lvdt] keys
// below, each checked as that key (its range, its choices), the [lvdt] values the defaults.
constexpr const char* kChannelKeys[] = {"address", "function", "register", "type", "word_order",
                                        "scale", "offset", "status_register"};

ConfigStatus parse_lvdt_channel(const IniDocument& d, const IniDocument::Entry& e, Config& c) {
  const auto bad = [&](ConfigError code, const std::string& what) -> ConfigStatus {
    std::string keys;
    for (const char* k : kChannelKeys) keys += std::string(keys.empty() ? "" : " ") + k + "=";
    return fail(code, strprintf("%s[lvdt] channel = '%s': %s (allowed: ID of 1 .. 15 characters A-Z a-z 0-9 - _ ., "
                                "then any of %s)",
                                where(d, e).c_str(), e.value.c_str(), what.c_str(), keys.c_str()));
  };
  const std::vector<std::string> parts = words(e.value);
  if (parts.empty()) return bad(ConfigError::BadValue, "no channel id");
  const std::string& id = parts[0];
  if (id.size() > 15 || id.find('=') != std::string::npos ||
      id.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_.") != std::string::npos)
    return bad(ConfigError::BadValue, "'" + id + "' is not a channel id");
  for (const auto& ch : c.lvdt.channels)
    if (ch.id == id) return bad(ConfigError::BadValue, "duplicate channel id " + id);
  if (c.lvdt.channels.size() >= hal::lvdt::kMaxChannels)
    return bad(ConfigError::OutOfRange, strprintf("more than %zu channels", hal::lvdt::kMaxChannels));
  Config tmp;
  tmp.lvdt = c.lvdt;  // the [lvdt] keys are the defaults
  for (size_t i = 1; i < parts.size(); ++i) {
    const size_t eq = parts[i].find('=');
    const std::string key = parts[i].substr(0, eq);
    bool known = false;
    for (const char* k : kChannelKeys) known = known || key == k;
    if (eq == std::string::npos || !known) return bad(ConfigError::UnknownKey, "unknown channel key '" + key + "'");
    if (auto st = assign(*find_field(kLvdtSection, key.c_str()), parts[i].substr(eq + 1), "", &tmp); !st)
      return bad(st.code(), st.message());
  }
  c.lvdt.channels.push_back(tmp.lvdt.key_channel(id));
  return {};
}

// The entries [section] key of the last document that has any, each parsed into c.
template <class Parse>
ConfigStatus parse_list(std::span<const IniDocument* const> docs, const char* section, const char* key, Parse parse,
                        Config& c) {
  for (size_t i = docs.size(); i-- > 0;) {
    bool any = false;
    for (const auto& e : docs[i]->entries())
      if (e.section == section && e.key == key) {
        any = true;
        if (auto st = parse(*docs[i], e, c); !st) return st;
      }
    if (any) break;
  }
  return {};
}

}  // namespace

ConfigResult<Config> build_config(std::span<const IniDocument* const> docs) {
  Config c;
  for (const IniDocument* d : docs)
    if (auto st = check_known(*d); !st) return st.error();
  for (const auto& f : schema()) {
    const IniDocument* src = nullptr;
    const IniDocument::Entry* hit = nullptr;
    for (const IniDocument* d : docs)
      if (const auto* e = d->find(f.section, f.key)) src = d, hit = e;
    if (hit) {
      if (auto st = assign(f, hit->value, where(*src, *hit), &c); !st) return st.error();
    } else if (f.fallback) {
      if (auto st = assign(f, f.fallback, "(default) ", &c); !st) return st.error();
    } else {
      std::string files;
      for (const IniDocument* d : docs) files += (files.empty() ? "" : ", ") + d->file();
      return fail(ConfigError::Missing, strprintf("%s: [%s] %s is missing (required; allowed: %s)",
                                                  files.empty() ? "(no file)" : files.c_str(), f.section, f.key,
                                                  allowed(f).c_str()));
    }
  }
  // The control points are a list: the last document that has any gives all of them; the
  // LVDT channels likewise (none = one channel LVDT1 of the [lvdt] keys).
  if (auto st = parse_list(docs, kPointSection, kPointKey, parse_point, c); !st) return st.error();
  if (auto st = parse_list(docs, kLvdtSection, kLvdtChannelKey, parse_lvdt_channel, c); !st) return st.error();
  if (c.lvdt.channels.empty()) c.lvdt.channels.push_back(c.lvdt.key_channel());
  return c;
}

ConfigResult<Config> load_config(std::span<const std::filesystem::path> files) {
  std::vector<IniDocument> docs;
  docs.reserve(files.size());
  for (const auto& f : files) {
    auto d = IniDocument::load(f);
    if (!d) return from_ini(d.error());
    docs.push_back(std::move(d.value()));
  }
  std::vector<const IniDocument*> ptrs;
  for (const auto& d : docs) ptrs.push_back(&d);
  return build_config(ptrs);
}

ConfigStatus check_value(std::string_view section, std::string_view key, std::string_view value) {
  const FieldSpec* f = find_field(section, key);
  if (!f)
    return fail(ConfigError::UnknownKey, strprintf("unknown key %.*s.%.*s (see 'config show')", int(section.size()),
                                                   section.data(), int(key.size()), key.data()));
  return assign(*f, std::string(value), "", nullptr);
}

std::vector<std::string> render_config(const Config& c) {
  std::vector<std::string> out;
  for (const auto& f : schema())
    out.push_back(std::string(f.section) + "." + f.key + " = " + format_value(f, c));
  for (const auto& p : c.control_points)
    out.push_back(strprintf("station.point = %s %.4f %.4f %.4f", p.name.c_str(), p.x, p.y, p.h));
  for (const auto& ch : c.lvdt.channels)
    out.push_back(strprintf("lvdt.channel = %s address=%lld function=%lld register=%lld type=%s word_order=%s scale=%g "
                            "offset=%g status_register=%s",
                            ch.id.c_str(), (long long)ch.address, (long long)ch.function, (long long)ch.reg,
                            ch.type.c_str(), ch.word_order.c_str(), ch.scale, ch.offset, ch.status_register.c_str()));
  return out;
}

}  // namespace firmware::config
