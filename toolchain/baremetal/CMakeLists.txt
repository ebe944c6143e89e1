# Bare-metal programs that link firmware_core for Cortex-M (see toolchain/README.md).
