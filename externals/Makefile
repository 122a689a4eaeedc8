# The Pd externals, built with Debian's pd-lib-builder. The core library comes from the
# top-level Makefile (NIW_CORE_LIB); run `make externals` there.
lib.name = niw
class.sources = $(sort $(filter-out niw_pd.cpp, $(wildcard *.cpp)))
cflags = -std=c++20 -I../dsp/include
ldlibs = $(NIW_CORE_LIB) -lpthread
datafiles = $(wildcard ../help/*-help.pd) niw-meta.pd ../README.md ../LICENSE
PDLIBBUILDER_DIR = /usr/share/pd-lib-builder
include $(PDLIBBUILDER_DIR)/Makefile.pdlibbuilder
