/* QEMU mps2-an386 (Cortex-M4F, AN386 FPGA image).
 * QEMU maps 4 MiB of "SSRAM1" at 0x0000_0000 (code, executed/booted from; -kernel
 * loads the ELF there and the core fetches the initial SP/PC from 0x0) and
 * 4 MiB of "SSRAM2/3" at 0x2000_0000 (data). Both are RAM in QEMU, so FLASH is
 * writable there; we still treat it as read-only flash, matching a real MCU. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}

/* cortex-m-rt defaults (kept explicit for readability):
 *   _stack_start = ORIGIN(RAM) + LENGTH(RAM)   initial SP, stack grows down
 *   _stack_end   = end of .bss/.uninit (= __sheap), lowest address the stack may reach
 * The whole gap between static RAM and the top of RAM is the stack, and the
 * `paint-stack` feature paints all of it at reset (~1M word stores; ~4M
 * instructions before main, not counted by any measurement in main).
 * To reserve a fixed-size stack instead (paints less, and makes the linker
 * fail if statics grow into it), uncomment:
 *   _stack_end = _stack_start - 256K;
 *   ASSERT(_stack_end >= __euninit, "firmware-sim: statics overlap the reserved stack");
 */
