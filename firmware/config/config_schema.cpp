#include "firmware/config/config_schema.hpp"

#include <cmath>

#include "core/common/strings.hpp"

namespace firmware::config {

using core::strprintf;

namespace {

// Accessors of the Config members, as plain function pointers for the table.
#define RGBDMON_INT(m) +[](Config& c) -> std::int64_t& { return c.m; }
#define RGBDMON_REAL(m) +[](Config& c) -> double& { return c.m; }
#define RGBDMON_TEXT(m) +[](Config& c) -> std::string& { return c.m; }

constexpr const char* kBauds = "1200|2400|4800|9600|19200|38400|57600|115200|230400|460800|921600";
using K = FieldKind;

const FieldSpec kSchema[] = {
    {"appliance", "id", K::Name, 1, 32, nullptr, nullptr, "", RGBDMON_TEXT(appliance_id)},
    {"appliance", "data_dir", K::Text, 1, 255, nullptr, nullptr, "", RGBDMON_TEXT(data_dir)},
    {"appliance", "schedule_interval_s", K::Integer, 60, 604800, nullptr, "3600", "s", RGBDMON_INT(schedule_interval_s)},
    {"appliance", "reference_epoch", K::Integer, 0, 9e15, nullptr, "0", "", RGBDMON_INT(reference_epoch)},
    {"appliance", "raw_quota_mb", K::Integer, 16, 1048576, nullptr, "1024", "MB", RGBDMON_INT(raw_quota_mb)},
    {"station", "tolerance_mm", K::Real, 0.1, 100, nullptr, "3.0", "mm", RGBDMON_REAL(station_tolerance_mm)},
    {"alarm", "dh_limit_mm", K::Real, 0.1, 1000, nullptr, "5.0", "mm", RGBDMON_REAL(alarm_dh_limit_mm)},
    {"alarm", "significance", K::Real, 0.0001, 0.5, nullptr, "0.05", "", RGBDMON_REAL(alarm_significance)},
    {"capacities", "image_width", K::Integer, 16, 16384, nullptr, nullptr, "px", RGBDMON_INT(capacities.image_width)},
    {"capacities", "image_height", K::Integer, 16, 16384, nullptr, nullptr, "px", RGBDMON_INT(capacities.image_height)},
    {"capacities", "scan_points", K::Integer, 1000, 5e7, nullptr, nullptr, "", RGBDMON_INT(capacities.scan_points)},
    {"capacities", "features", K::Integer, 10, 1e6, nullptr, nullptr, "", RGBDMON_INT(capacities.features)},
    {"capacities", "queue_depth", K::Integer, 1, 100000, nullptr, "64", "", RGBDMON_INT(capacities.queue_depth)},
    {"instrument", "protocol", K::Choice, 0, 0, "geocom|bundle|sim", "geocom", "", RGBDMON_TEXT(instrument.protocol)},
    {"instrument", "path", K::Text, 1, 255, nullptr, nullptr, "", RGBDMON_TEXT(instrument.path)},
    {"instrument", "baud", K::Integer, 1200, 921600, kBauds, "115200", "", RGBDMON_INT(instrument.baud)},
    {"instrument", "import_dir", K::Text, 1, 255, nullptr, "/var/lib/rgbdmon/import", "", RGBDMON_TEXT(instrument.import_dir)},
    {"instrument", "image", K::Choice, 0, 0, "ftr|export", "ftr", "", RGBDMON_TEXT(instrument.image)},
    {"instrument", "temperature_c", K::Real, -40, 60, nullptr, "12", "C", RGBDMON_REAL(instrument.temperature_c)},
    {"instrument", "pressure_hpa", K::Real, 500, 1100, nullptr, "1013.25", "hPa", RGBDMON_REAL(instrument.pressure_hpa)},
    {"lvdt", "protocol", K::Choice, 0, 0, "modbus|ascii|sim", "modbus", "", RGBDMON_TEXT(lvdt.protocol)},
    {"lvdt", "path", K::Text, 1, 255, nullptr, nullptr, "", RGBDMON_TEXT(lvdt.path)},
    {"lvdt", "baud", K::Integer, 1200, 921600, kBauds, "9600", "", RGBDMON_INT(lvdt.baud)},
    {"lvdt", "framing", K::Choice, 0, 0, "8N1|8E1|8O1|8N2", "8E1", "", RGBDMON_TEXT(lvdt.framing)},
    {"lvdt", "address", K::Integer, 1, 247, nullptr, "1", "", RGBDMON_INT(lvdt.address)},
    {"lvdt", "function", K::Integer, 3, 4, nullptr, "3", "", RGBDMON_INT(lvdt.function)},
    {"lvdt", "register", K::Integer, 0, 65534, nullptr, "0", "", RGBDMON_INT(lvdt.reg)},
    {"lvdt", "type", K::Choice, 0, 0, kLvdtTypes, "float32", "", RGBDMON_TEXT(lvdt.type)},
    {"lvdt", "word_order", K::Choice, 0, 0, "msw_first|lsw_first", "msw_first", "", RGBDMON_TEXT(lvdt.word_order)},
    {"lvdt", "scale", K::Real, -1e6, 1e6, nullptr, "1.0", "mm/unit", RGBDMON_REAL(lvdt.scale)},
    {"lvdt", "offset", K::Real, -1e6, 1e6, nullptr, "0", "mm", RGBDMON_REAL(lvdt.offset)},
    {"lvdt", "status_register", K::Choice, 0, 0, "yes|no", "yes", "", RGBDMON_TEXT(lvdt.status_register)},
    {"lvdt", "warmup_ms", K::Integer, 0, 60000, nullptr, "500", "ms", RGBDMON_INT(lvdt.warmup_ms)},
    {"gpio", "chip", K::Text, 1, 64, nullptr, "gpiochip0", "", RGBDMON_TEXT(gpio.chip)},
    {"gpio", "instrument_power", K::Text, 1, 32, nullptr, nullptr, "", RGBDMON_TEXT(gpio.instrument_power)},
    {"gpio", "sensor_power", K::Text, 1, 32, nullptr, nullptr, "", RGBDMON_TEXT(gpio.sensor_power)},
    {"gpio", "status_led", K::Text, 1, 32, nullptr, nullptr, "", RGBDMON_TEXT(gpio.status_led)},
    {"gpio", "alarm_out", K::Text, 1, 32, nullptr, nullptr, "", RGBDMON_TEXT(gpio.alarm_out)},
    {"gpio", "wake_in", K::Text, 1, 32, nullptr, nullptr, "", RGBDMON_TEXT(gpio.wake_in)},
    {"watchdog", "path", K::Text, 1, 255, nullptr, "none", "", RGBDMON_TEXT(watchdog.path)},
    {"watchdog", "timeout_s", K::Integer, 1, 3600, nullptr, "60", "s", RGBDMON_INT(watchdog.timeout_s)},
    {"rtc", "wakealarm", K::Text, 1, 255, nullptr, "none", "", RGBDMON_TEXT(rtc.wakealarm)},
    {"uplink", "host", K::Text, 0, 255, nullptr, "", "", RGBDMON_TEXT(uplink.host)},
    {"uplink", "port", K::Integer, 1, 65535, nullptr, "8883", "", RGBDMON_INT(uplink.port)},
    {"uplink", "ca", K::Text, 0, 255, nullptr, "", "", RGBDMON_TEXT(uplink.ca)},
    {"uplink", "cert", K::Text, 0, 255, nullptr, "", "", RGBDMON_TEXT(uplink.cert)},
    {"uplink", "key", K::Text, 0, 255, nullptr, "", "", RGBDMON_TEXT(uplink.key)},
    {"uplink", "window", K::Window, 0, 0, nullptr, "00:00-24:00", "", RGBDMON_TEXT(uplink.window)},
    {"console", "pin_file", K::Text, 1, 255, nullptr, "/etc/rgbdmon/console.pin", "", RGBDMON_TEXT(console.pin_file)},
    {"console", "pin_attempts", K::Integer, 1, 10, nullptr, "3", "", RGBDMON_INT(console.pin_attempts)},
    {"console", "pin_lockout_s", K::Integer, 5, 86400, nullptr, "300", "s", RGBDMON_INT(console.pin_lockout_s)},
    {"console", "socket", K::Text, 1, 107, nullptr, "/run/rgbdmon/console.sock", "", RGBDMON_TEXT(console.socket)},
    {"console", "line_max", K::Integer, 40, 512, nullptr, "200", "", RGBDMON_INT(console.line_max)},
    {"cycle", "wake_ms", K::Integer, 10, 600000, nullptr, "5000", "ms", RGBDMON_INT(cycle.wake_ms)},
    {"cycle", "power_up_ms", K::Integer, 0, 600000, nullptr, "200", "ms", RGBDMON_INT(cycle.power_up_ms)},
    {"cycle", "instrument_ms", K::Integer, 100, 600000, nullptr, "10000", "ms", RGBDMON_INT(cycle.instrument_ms)},
    {"cycle", "station_check_ms", K::Integer, 100, 3600000, nullptr, "30000", "ms", RGBDMON_INT(cycle.station_check_ms)},
    {"cycle", "image_ms", K::Integer, 100, 600000, nullptr, "30000", "ms", RGBDMON_INT(cycle.image_ms)},
    {"cycle", "scan_ms", K::Integer, 100, 7200000, nullptr, "120000", "ms", RGBDMON_INT(cycle.scan_ms)},
    {"cycle", "lvdt_ms", K::Integer, 10, 60000, nullptr, "500", "ms", RGBDMON_INT(cycle.lvdt_ms)},
    {"cycle", "processing_ms", K::Integer, 1000, 3600000, nullptr, "300000", "ms", RGBDMON_INT(cycle.processing_ms)},
    {"cycle", "persist_ms", K::Integer, 100, 600000, nullptr, "30000", "ms", RGBDMON_INT(cycle.persist_ms)},
    {"cycle", "uplink_ms", K::Integer, 100, 600000, nullptr, "10000", "ms", RGBDMON_INT(cycle.uplink_ms)},
};

#undef RGBDMON_INT
#undef RGBDMON_REAL
#undef RGBDMON_TEXT

std::string number(double v) {
  if (std::fabs(v) >= 1e6 && v == std::floor(v)) return strprintf("%.0f", v);
  return strprintf("%g", v);
}

}  // namespace

std::span<const FieldSpec> schema() { return kSchema; }

const FieldSpec* find_field(std::string_view section, std::string_view key) {
  for (const auto& f : kSchema)
    if (section == f.section && key == f.key) return &f;
  return nullptr;
}

std::string allowed(const FieldSpec& f) {
  const std::string unit = *f.unit ? std::string(" ") + f.unit : "";
  switch (f.kind) {
    case FieldKind::Integer:
      if (f.choices) return std::string("one of ") + f.choices;
      return "integer " + number(f.min) + " .. " + number(f.max) + unit;
    case FieldKind::Real: return "number " + number(f.min) + " .. " + number(f.max) + unit;
    case FieldKind::Text: return "text of " + number(f.min) + " .. " + number(f.max) + " characters";
    case FieldKind::Name: return "text of " + number(f.min) + " .. " + number(f.max) + " characters A-Z a-z 0-9 - _ .";
    case FieldKind::Choice: return std::string("one of ") + f.choices;
    case FieldKind::Window: return "HH:MM-HH:MM (UTC, 00:00 .. 24:00)";
  }
  return "";
}

std::string format_value(const FieldSpec& f, const Config& c) {
  Config& m = const_cast<Config&>(c);  // the accessors only read here
  if (auto* get = std::get_if<std::int64_t& (*)(Config&)>(&f.target)) return strprintf("%lld", (long long)(*get)(m));
  if (auto* get = std::get_if<double& (*)(Config&)>(&f.target)) return strprintf("%g", (*get)(m));
  return (*std::get_if<std::string& (*)(Config&)>(&f.target))(m);
}

}  // namespace firmware::config
