# The sawtooth version, read by the full build and by the plugin-only build (plugin/).
set(SAWTOOTH_VERSION 0.1.0)
