/* armv6m.ld: the ARMv6-M build. QEMU's mps2-an385 (Cortex-M3) has 4 MiB of ZBT SSRAM1 at
   0x00000000 and 4 MiB of SSRAM2&3 at 0x20000000; QEMU's microbit (nRF51822, a real ARMv6-M
   Cortex-M0) has 256 KiB of flash at 0x00000000 and 16 KiB of RAM at 0x20000000. The regions here
   are the nRF51's, which lie inside the AN385's, so one image boots on both machines, and the
   budget is that of a small Cortex-M0+ part. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 16K
}
__stack_size = 4K;
INCLUDE sections.ld
