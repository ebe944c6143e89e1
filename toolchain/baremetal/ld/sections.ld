/* sections.ld: the output layout every glidepath bare-metal image shares. The board script that
   INCLUDEs it defines the FLASH and RAM regions and __stack_size. */
ENTRY(Reset_Handler)

SECTIONS
{
  /* The vector table must sit at the start of FLASH: the core loads SP and PC from it at reset. */
  .text :
  {
    KEEP(*(.vectors))
    *(.text .text.*)
    . = ALIGN(4);
  } > FLASH

  .rodata :
  {
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > FLASH

  /* Unwind tables: empty for the firmware (no exceptions), but libgcc may carry a few. */
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > FLASH

  /* Static constructors, run by Reset_Handler (there is no crt0). */
  .init_array :
  {
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH

  /* Initialised data: stored in FLASH, copied to RAM by Reset_Handler. */
  .data :
  {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH
  __data_load = LOADADDR(.data);

  .bss (NOLOAD) :
  {
    __bss_start = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM

  /* No heap: `end` marks where one would start, for newlib's _sbrk, which only a program that
     breaks the rules links (the link check rejects such a program). */
  PROVIDE(end = __bss_end);

  /* The stack fills the top of RAM; the link fails when it no longer fits after .bss. */
  .stack (NOLOAD) :
  {
    . = ALIGN(8);
    . = . + __stack_size;
  } > RAM
  __stack_top = ORIGIN(RAM) + LENGTH(RAM);
  ASSERT(ADDR(.stack) + SIZEOF(.stack) <= __stack_top, "RAM overflow: .data + .bss + stack do not fit")
}
