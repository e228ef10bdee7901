/* Test-only stand-in for Windows' bcryptprimitives.dll, which Wine 8.0 does not have:
 * Rust's standard library imports ProcessPrng from it (real Windows has the DLL since
 * Windows 10), so the FMU's DLL does not load under that Wine without it.
 * tests/fmu/test_platforms.py builds it into the Wine test folder beside the host;
 * it is never part of an archive. ProcessPrng fills the buffer from RtlGenRandom
 * (advapi32's SystemFunction036) and, like the real one, always succeeds. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x40000000 ? 0x40000000 : (ULONG)length;
        if (!SystemFunction036(data, chunk)) return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
