/* A stand-in bcryptprimitives.dll for the Windows test under Wine only; it is
 * never shipped. Rust's standard library on Windows imports ProcessPrng from
 * bcryptprimitives.dll (present on Windows 10 and later); Wine 8 has no such
 * DLL, so the FMU's DLL would not load there. This one forwards to
 * RtlGenRandom (advapi32's SystemFunction036), which Wine has. Placed beside
 * the test program, whose folder Windows searches first for a DLL's imports. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG n = length > 0x40000000 ? 0x40000000 : (ULONG)length;
        if (!SystemFunction036(data, n)) return FALSE;
        data += n;
        length -= n;
    }
    return TRUE;
}
