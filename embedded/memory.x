/* MPS2-AN386 (Cortex-M4F) as qemu-system-arm models it: 4 MiB of ZBT SSRAM1 at 0 holds the
   image and the vector table (the board's code memory, standing in for flash here), 4 MiB of
   ZBT SSRAM2/3 at 0x20000000 is the data RAM. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
