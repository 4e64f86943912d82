# The GPIO component's simulated chip (SimGpioChip, [gpio] chip = sim on the sim board).
# Tests and the sim board only, never the product (ProductBinary.CarriesNoSimulator).
rgbdmon_module(hal_gpio_sim DEPS hal_gpio hal_device)
