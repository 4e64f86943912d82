# The clock component's simulated clock (SimClock, header-only): tests and the sim board.
rgbdmon_module(hal_clock_sim DEPS hal_clock)
