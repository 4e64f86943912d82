# hal/simline: the lines simulated devices stand on: pseudo-terminals (pty, SimSerialDevice)
# for the serial devices (hal/geocom/sim, hal/lvdt/sim) and a simulated GPIO chip (sim_gpio).
# Never in the product (tests/firmware/board ProductBinary.CarriesNoSimulator).
rgbdmon_module(hal_simline DEPS hal_device hal_gpio core_protocol Threads::Threads)
