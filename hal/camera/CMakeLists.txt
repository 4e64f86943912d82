rgbdmon_module(hal_camera DEPS hal_device rgbdmon_opencv)
