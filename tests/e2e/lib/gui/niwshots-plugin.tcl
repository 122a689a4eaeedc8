# A Pd GUI plugin for tests/e2e/gui_patches.sh, loaded only when that test puts this
# folder on the search path and sets NIW_GUI_LIST. It opens the patches listed there (one
# "folder name" a line) in turn, waits until each window has finished drawing, saves a
# screenshot of every window it opened (ImageMagick import; a patch with a demo, given as
# a third word, plays it for 1 s first; a help patch's [pd reference] is shot too), writes
# the canvas items' boxes for the layout check, closes the patch and goes on; at the end it
# writes every console line of level error and every Tcl error to NIW_GUI_OUT/console.txt
# and quits.
if {![info exists ::env(NIW_GUI_LIST)]} { return }

namespace eval ::niwshots {
    variable queue {}
    variable out $::env(NIW_GUI_OUT)
    variable errors {}
}

# every error line the GUI posts, and every Tcl error it reports
proc ::niwshots::onlog {command op} {
    lassign $command proc object_id level message
    if {$level <= 1} { lappend ::niwshots::errors "level $level: $message" }
}
trace add execution ::pdwindow::logpost enter ::niwshots::onlog
proc bgerror {message} {
    lappend ::niwshots::errors "(Tcl) background error: $message $::errorInfo"
}

proc ::niwshots::toplevels {} {
    set found {}
    foreach w [winfo children .] {
        if {[string match {.x*} $w] && [winfo exists $w.c]} { lappend found $w }
    }
    return $found
}

proc ::niwshots::start {} {
    variable queue
    variable out
    # the font metrics this GUI measured and told pd (size width height ...): Pd asks for
    # at most its nominal ones and the fonts installed decide the rest
    set f [open [file join $out fonts.txt] w]
    puts $f $::font_measured
    close $f
    set f [open $::env(NIW_GUI_LIST)]
    foreach line [split [read $f] "\n"] {
        if {[string trim $line] ne ""} { lappend queue $line }
    }
    close $f
    after 200 ::niwshots::next
}

proc ::niwshots::next {} {
    variable queue
    variable out
    if {[llength $queue] == 0} {
        set f [open [file join $out console.txt] w]
        foreach e $::niwshots::errors { puts $f [string trim $e] }
        close $f
        pdsend "pd quit"
        return
    }
    set item [lindex $queue 0]
    set queue [lrange $queue 1 end]
    lassign $item dir name demo subs
    if {$demo eq "-"} { set demo "" }
    set ::niwshots::subs [split $subs ","]
    set before [toplevels]
    pdsend "pd open [enquote_path $name] [enquote_path $dir]"
    after 80 [list ::niwshots::wait $name $before -1 0 $demo]
}

# waits until the new windows exist and their item count has not changed for 60 ms
proc ::niwshots::wait {name before lastcount tries demo} {
    set new {}
    foreach w [toplevels] { if {[lsearch -exact $before $w] < 0} { lappend new $w } }
    set count 0
    foreach w $new { incr count [llength [$w.c find all]] }
    if {[llength $new] == 0 || $count != $lastcount} {
        if {$tries < 150} {
            after 60 [list ::niwshots::wait $name $before $count [expr {$tries + 1}] $demo]
            return
        }
        lappend ::niwshots::errors "level 1: $name: no window drew within 9 s"
    }
    update idletasks
    if {$demo ne ""} {
        # a patch with a recorded demo: play it for 1 s so the screenshot shows the map alive
        pdsend "$demo 1"
        after 1000 [list ::niwshots::shoot $name $new $demo]
    } else {
        after 50 [list ::niwshots::shoot $name $new $demo]
    }
}

proc ::niwshots::shoot {name windows demo} {
    variable out
    set base [file rootname $name]
    set k 0
    set dump [open [file join $out $base.items] w]
    foreach w $windows {
        # Pd decides on scroll bars while a window is still being drawn and not always
        # again once it has its size: ask as Pd does on the next resize
        ::pdtk_canvas::pdtk_canvas_getscroll $w.c
        update
        set shot [file join $out $base.png]
        if {$k > 0} { set shot [file join $out "$base-$k.png"] }
        if {[catch {exec import -window [wm frame $w] $shot} err]} {
            lappend ::niwshots::errors "level 1: $name: screenshot failed: $err"
        }
        puts $dump "window $k [wm title $w] [winfo width $w.c] [winfo height $w.c]"
        foreach id [$w.c find all] {
            set type [$w.c type $id]
            set line "item $k $type [$w.c bbox $id] | [$w.c gettags $id]"
            if {$type eq "text"} { append line " | [string map {"\n" "\\n"} [$w.c itemcget $id -text]]" }
            # a line (a wire, a box outline): its exact points (its bbox is wider than the line)
            if {$type eq "line"} {
                append line " | [$w.c coords $id]"
            }
            puts $dump $line
        }
        incr k
    }
    close $dump
    if {$demo ne ""} { pdsend "$demo 0" }
    # a help patch: its [pd reference] window too (the subpatch listens to pd-reference)
    if {[string match "*-help.pd" $name]} {
        set before [toplevels]
        pdsend "pd-reference vis 1"
        after 100 [list ::niwshots::wait_reference $name $windows $before -1 0]
        return
    }
    close_patch $name $windows
}

proc ::niwshots::wait_reference {name windows before lastcount tries} {
    variable out
    set new {}
    foreach w [toplevels] { if {[lsearch -exact $before $w] < 0} { lappend new $w } }
    set count 0
    foreach w $new { incr count [llength [$w.c find all]] }
    if {([llength $new] == 0 || $count != $lastcount) && $tries < 80} {
        after 60 [list ::niwshots::wait_reference $name $windows $before $count [expr {$tries + 1}]]
        return
    }
    if {[llength $new] == 0} {
        lappend ::niwshots::errors "level 1: $name: its \[pd reference\] did not open"
    } else {
        update idletasks
        # Pd decides on scroll bars while a window is still being drawn and not always
        # again once it has its size: ask as Pd does on the next resize
        ::pdtk_canvas::pdtk_canvas_getscroll [lindex $new 0].c
        update
        set w [lindex $new 0]
        set dump [open [file join $out "[file rootname $name]-reference.items"] w]
        puts $dump "window 0 [wm title $w] [winfo width $w.c] [winfo height $w.c] bbox [$w.c bbox all]"
        close $dump
        set shot [file join $out "[file rootname $name]-reference.png"]
        if {[catch {exec import -window [wm frame [lindex $new 0]] $shot} err]} {
            lappend ::niwshots::errors "level 1: $name: reference screenshot failed: $err"
        }
        pdsend "pd-reference vis 0"
    }
    close_patch $name $windows
}

# the patch's subpatches (the fourth word of its line, names joined by commas), each
# opened, shot as NAME--SUB.png and closed before the patch closes
proc ::niwshots::close_patch {name windows} {
    if {[llength $::niwshots::subs] > 0} {
        set sub [lindex $::niwshots::subs 0]
        set ::niwshots::subs [lrange $::niwshots::subs 1 end]
        set before [toplevels]
        pdsend "pd-$sub vis 1"
        after 100 [list ::niwshots::wait_sub $name $windows $sub $before -1 0]
        return
    }
    # close the patch's own window (that closes its open subpatches too)
    set top [lindex $windows 0]
    foreach w $windows { if {[string match "$name*" [wm title $w]]} { set top $w } }
    if {$top ne ""} { pdsend "$top menuclose 1" }
    after 50 ::niwshots::next
}

after 300 ::niwshots::start

proc ::niwshots::wait_sub {name windows sub before lastcount tries} {
    variable out
    set new {}
    foreach w [toplevels] { if {[lsearch -exact $before $w] < 0} { lappend new $w } }
    set count 0
    foreach w $new { incr count [llength [$w.c find all]] }
    if {([llength $new] == 0 || $count != $lastcount) && $tries < 60} {
        after 60 [list ::niwshots::wait_sub $name $windows $sub $before $count [expr {$tries + 1}]]
        return
    }
    if {[llength $new] == 0} {
        lappend ::niwshots::errors "level 1: $name: its \[pd $sub\] did not open"
    } else {
        set w [lindex $new 0]
        update idletasks
        ::pdtk_canvas::pdtk_canvas_getscroll $w.c
        update
        set base "[file rootname $name]--$sub"
        if {[catch {exec import -window [wm frame $w] [file join $out $base.png]} err]} {
            lappend ::niwshots::errors "level 1: $name: screenshot of \[pd $sub\] failed: $err"
        }
        pdsend "pd-$sub vis 0"
    }
    after 50 [list ::niwshots::close_patch $name $windows]
}
