/* Linker script of the qemu test images: ARM MPS2 with AN386 (Cortex-M4),
 * as qemu-system-arm -M mps2-an386 models it: ZBT SSRAM1 4 MiB at
 * 0x00000000 (code, the vector table at 0), SSRAM2/3 4 MiB at 0x20000000
 * (data). ARM Application Note AN386, memory map. The test images are not
 * held to the firmware's budget (hal/stm32g4/stm32g474re.ld is). */
ENTRY(ig_target_reset_handler)

MEMORY
{
    CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

STACK_SIZE = 256K;

SECTIONS
{
    .text : ALIGN(4)
    {
        KEEP(*(.vectors))
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > CODE

    .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > CODE

    .data : ALIGN(4)
    {
        ig_ld_data_start = .;
        *(.data .data.*)
        . = ALIGN(4);
        ig_ld_data_end = .;
    } > RAM AT > CODE
    ig_ld_data_load = LOADADDR(.data);

    .bss (NOLOAD) : ALIGN(4)
    {
        ig_ld_bss_start = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(4);
        ig_ld_bss_end = .;
    } > RAM

    .stack (NOLOAD) : ALIGN(8)
    {
        ig_ld_stack_bottom = .;
        . = . + STACK_SIZE;
        ig_ld_stack_top = .;
    } > RAM

    /DISCARD/ : { *(.comment) *(.ARM.attributes.discard) }
}
