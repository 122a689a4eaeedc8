# The Pd externals, built with Debian's pd-lib-builder. The core library comes from the
# top-level Makefile (NIW_CORE_LIB); run `make externals` there.
lib.name = niw
class.sources = $(sort $(filter-out niw_pd.cpp, $(wildcard *.cpp)))
cflags = -std=c++20 -I../dsp/include -I/usr/include/eigen3
ldlibs = $(NIW_CORE_LIB) -lsndfile -lfftw3 -lpthread
# The deken package ships libsndfile and FFTW in niw/lib (mk/deken.sh): the objects look
# there first. An old-style run path (DT_RPATH) also covers those libraries' own
# dependencies (libsndfile's codecs); where niw/lib is absent the system's are used.
ldflags = '-Wl,--disable-new-dtags,-rpath,$$ORIGIN/lib'
datafiles = $(wildcard ../help/*-help.pd) $(wildcard ../help/*.csv) $(wildcard ../help/*.wav) niw-meta.pd ../README.md ../LICENSE
PDLIBBUILDER_DIR = /usr/share/pd-lib-builder
include $(PDLIBBUILDER_DIR)/Makefile.pdlibbuilder

# pd-lib-builder only tracks .h prerequisites, and only for `make all`: every object also
# depends on the adapter and the core's headers, and every binary on the core library.
$(class.sources:.cpp=.o): $(wildcard *.hpp) $(shell find ../dsp/include -name '*.h*')
$(class.sources:.cpp=.$(extension)): $(NIW_CORE_LIB)

# The help patches' example data in folders of their own (help/trloc-example: the
# footprint library and walk trloc~-help.pd plays), installed beside the help patches.
helpdirs = trloc-example
install: install-helpdirs
install-helpdirs: all
	$(foreach v, $(helpdirs), $(INSTALL_DIR) "$(installpath)/$v";)
	$(foreach v, $(helpdirs), $(INSTALL_DATA) $(wildcard ../help/$v/*) "$(installpath)/$v";)
