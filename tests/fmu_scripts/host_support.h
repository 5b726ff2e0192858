/* What the C hosts of tests/fmu_scripts share: loading a shared library on Linux and Windows
   (OPEN, SYMBOL, CLOSE) and a logger, keep_message, that keeps the FMU's newest message in
   last_message. Each host is one translation unit, so the definitions here are static. */
#ifndef HOST_SUPPORT_H
#define HOST_SUPPORT_H

#include <stdarg.h>
#include <stdio.h>

#include "fmi2Functions.h"

#ifdef _WIN32
#include <windows.h>
#define OPEN(path) ((void *)LoadLibraryA(path))
#define SYMBOL(library, name) ((void *)GetProcAddress((HMODULE)(library), name))
#define CLOSE(library) FreeLibrary((HMODULE)(library))
#else
#include <dlfcn.h>
#define OPEN(path) dlopen(path, RTLD_NOW | RTLD_LOCAL)
#define SYMBOL(library, name) dlsym(library, name)
#define CLOSE(library) dlclose(library)
#endif

#ifndef HOST_OWN_LOGGER /* defined by a host that logs its own way */
/* The newest message the FMU logged, whatever its status. */
static char last_message[4096];

static void keep_message(fmi2ComponentEnvironment environment, fmi2String name,
                         fmi2Status status, fmi2String category, fmi2String message, ...)
{
    (void)environment, (void)name, (void)status, (void)category;
    va_list arguments;
    va_start(arguments, message);
    vsnprintf(last_message, sizeof last_message, message, arguments);
    va_end(arguments);
}
#endif

#endif
