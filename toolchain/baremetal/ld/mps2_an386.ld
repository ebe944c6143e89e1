/* mps2_an386.ld: QEMU's mps2-an386 (Cortex-M4). Code runs from ZBT SSRAM1 at 0x00000000 (4 MiB),
   data from ZBT SSRAM2&3 at 0x20000000 (4 MiB), as in Arm's AN386 and QEMU's hw/arm/mps2.c. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
__stack_size = 16K;
INCLUDE sections.ld
