/* QEMU microbit (BBC micro:bit, nRF51822, Cortex-M0): 256 KiB of flash at 0x0000_0000 and
 * 16 KiB of RAM at 0x2000_0000. The ARMv6-M (thumbv6m-none-eabi) build of the image links
 * with this file instead of memory.x (build.rs picks it by target). */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   : ORIGIN = 0x20000000, LENGTH = 16K
}
