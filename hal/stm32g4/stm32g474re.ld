/* Linker script of the impactguard firmware on the STM32G474RE.
 * Physical memory (RM0440 memory map; STM32G474xE datasheet): flash 512 KiB
 * at 0x0800 0000, SRAM1+SRAM2 96 KiB at 0x2000 0000 plus CCM SRAM 32 KiB
 * (128 KiB in all). The project's budget (issue 6) is at most 128 KiB of
 * flash including the tables and 32 KiB of RAM, so the regions below are
 * the budget, not the chip: a build that exceeds it fails to link, and
 * hal/stm32g4/check_firmware.sh reports the margin. */
ENTRY(ig_stm32g4_reset_handler)

MEMORY
{
    FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 128K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 32K
}

/* the stack budget, checked against the static worst case by
 * check_firmware.sh; the main loop is the only thread, interrupts nest on it */
STACK_SIZE = 8K;

SECTIONS
{
    .isr_vector : ALIGN(4)
    {
        KEEP(*(.vectors))
    } > FLASH

    /* the image's robot, rate and build ID as text (firmware/targets/stm32g4/main.c) */
    .ig_build_info : ALIGN(4)
    {
        KEEP(*(.ig_build_info))
    } > FLASH

    .text : ALIGN(4)
    {
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > FLASH

    .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

    .data : ALIGN(4)
    {
        ig_ld_data_start = .;
        *(.data .data.*)
        . = ALIGN(4);
        ig_ld_data_end = .;
    } > RAM AT > FLASH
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
}
