/* Linker script of the impactguard firmware on the STM32G474RE.
 * Physical memory (RM0440 memory map; STM32G474xE datasheet): flash 512 KiB
 * at 0x0800 0000, SRAM1+SRAM2 96 KiB at 0x2000 0000 plus CCM SRAM 32 KiB
 * (128 KiB in all). The project's budget (issue 6) is at most 128 KiB of
 * flash including the tables and 32 KiB of RAM, so the regions below are
 * the budget, not the chip: a build that exceeds it fails to link, and
 * hal/stm32g4/check_firmware.sh reports the margin.
 *
 * THIS COPY is for the CiA 402 gateway image (build/stm32g4/impactguard_gateway.elf)
 * only: the second FDCAN driver state and the gateway need about 7 KiB of RAM
 * and 2 KiB of flash more, which the 32/128 KiB budget of the one-bus image
 *  does not leave; the regions are the first 160 KiB of flash and 48 KiB of
 * SRAM1 of the chip instead (a copy of stm32g474re.ld with these two lengths). */
ENTRY(ig_stm32g4_reset_handler)

MEMORY
{
    FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 160K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 48K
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
