#pragma once
// ModbusLvdt: DisplacementSensor for an LVDT conditioner with Modbus RTU output.
// Reads registers A, A+1 (float32, configurable word order; mm = float * scale) and, if
// status_register, A+2 (bit 0 no probe, bit 1 over-range: the layout of
// hal/lvdt/sim/sim_lvdt.hpp). Non-finite values or |mm| > range_mm are OverRange.
// Timeouts are retried `retries` times; exceptions and frame errors are not.
#include <chrono>
#include <cstdint>

#include "hal/lvdt/codec/modbus_rtu.hpp"
#include "hal/lvdt/codec/register_value.hpp"
#include "hal/clock/clock.hpp"
#include "hal/lvdt/displacement_sensor.hpp"
#include "hal/serial/serial_port.hpp"

namespace hal::lvdt {

struct ModbusLvdtConfig {
  uint8_t slave = 1;
  uint8_t function = kModbusReadHolding;  // or kModbusReadInput
  uint16_t address = 0;
  WordOrder order = WordOrder::HighFirst;  // int32 and float32 only
  double scale = 1.0;  // mm per unit of the value
  bool status_register = true;
  double range_mm = 1e9;
  std::chrono::milliseconds timeout{500};
  int retries = 1;
  DataType type = DataType::Float32;
  double offset = 0;  // mm added after scaling
};

class ModbusLvdt final : public DisplacementSensor {
 public:
  ModbusLvdt(serial::SerialPort& port, clock::Clock& clock, ModbusLvdtConfig config);
  core::Result<Displacement, SensorError> read() override;
  const std::string& device() const override { return port_.path(); }

 private:
  serial::SerialPort& port_;
  clock::Clock& clock_;
  ModbusLvdtConfig config_;
  ModbusResponseParser parser_;
};

}  // namespace hal::lvdt
