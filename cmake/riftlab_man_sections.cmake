# The man pages' sections beyond --help, included by cmake/riftlab_manpages.cmake: FILES,
# ENVIRONMENT, the DK1 udev step (DEVICE ACCESS), EXAMPLES per page, and SEE ALSO (every other page, made there).
# help2man --include format: "[SECTION]" lines, then roff. %UDEV_RULE% is replaced by the installed rule's name.
# ENVIRONMENT lists every variable riftlab's code reads (grep getenv in app/ render/ bench/).
set(riftlab_man_common [=[
[FILES]
.TP
.I $XDG_CONFIG_HOME/riftlab/config.json
The config file (else \fI~/.config/riftlab/config.json\fR; \fB\-\-config\fR \fIFILE\fR names another).
Every parameter with its unit, default and range: \fBriftlab demo \-\-print\-config\fR.
.TP
.I <folder of the executable>/../share/riftlab/
The shaders (\fIshaders/\fR) and the test scene (\fIassets/scene.txt\fR), or \fB$RIFTLAB_DATA_DIR\fR;
\fI/usr/share/riftlab\fR for the Debian package.
.TP
.I riftlab\-demo/<date>\-<time>\-XXXXXX/
A headless demo's \fIframe_NNNN.png\fR and \fIframes.csv\fR, in a new folder under the current one
(\fB\-\-out\fR \fIDIR\fR: that folder, an earlier run's frames replaced); \fB\-\-screenshot\-dir\fR \fIDIR\fR gets
\fIhmd.png\fR and \fIdesktop.png\fR.
.TP
.I OUT.partial
\fBrecord\fR and \fBsim\fR stream into \fIOUT.partial\fR and rename it to \fIOUT\fR when they end (Ctrl\-C too);
\fBriftlab recover\fR \fIOUT.partial\fR makes a log of one that a killed run left.
.TP
.I \-\-out DIR
The eval commands' results (\fIresults.csv\fR, \fIresults.json\fR, CSV series, PNG plots); an existing folder is
kept unless \fB\-\-force\fR.
.TP
.I /usr/lib/udev/rules.d/%UDEV_RULE%
The DK1's udev rule (\fI<prefix>/lib/udev/rules.d/\fR for \fBcmake \-\-install\fR); see DEVICE ACCESS.
.TP
.I /usr/share/doc/riftlab/
README.md and docs/ (the full description of every command, the config table, the log format).
[ENVIRONMENT]
.TP
.B RIFTLAB_DATA_DIR
The folder holding \fIshaders/\fR and \fIassets/\fR, used instead of the one next to the executable (an unusable
folder is an error, never a silent fall\-back).
.TP
.B XDG_CONFIG_HOME\fR, \fBHOME
Where the config file is looked for (\fI$XDG_CONFIG_HOME/riftlab/config.json\fR, else
\fI$HOME/.config/riftlab/config.json\fR).
.TP
.B DISPLAY\fR, \fBWAYLAND_DISPLAY
With neither set (or with \fB\-\-headless\fR) the demo renders offscreen with OSMesa and writes PNG frames.
.TP
.B LP_NUM_THREADS
Mesa llvmpipe's rasterizer threads (read by Mesa); \fBriftlab\-bench render\fR prints it with its figures.
[DEVICE ACCESS]
riftlab reads the DK1 tracker (USB 2833:0001) through its hidraw node, which needs read/write access: the udev rule
\fI%UDEV_RULE%\fR gives it to the user at the seat (TAG+="uaccess"; its number is below systemd's
\fI73\-seat\-late.rules\fR, where that tag is applied) and to the \fBplugdev\fR group. The Debian package installs it
and reloads udev. By hand:
.PP
.nf
.RS
sudo cp assets/udev/%UDEV_RULE% /etc/udev/rules.d/
sudo udevadm control \-\-reload\-rules && sudo udevadm trigger \-\-subsystem\-match=hidraw
.RE
.fi
.PP
then unplug and replug the DK1. \fBriftlab info\fR names the DK1's hidraw node and says whether it opens
("permission denied": the rule is missing or not applied; "busy": another program holds it; "none": no DK1 on the
bus). Fedora and Arch have no plugdev group: there uaccess serves the seat user; for others, create the group or set
GROUP in the rule to one they are in.
]=])

# EXAMPLES, one block per page (the page's name after riftlab_man_examples_); a page without one gets the generic.
set(riftlab_man_examples_generic [=[
.nf
riftlab demo \-\-headless \-\-frames 60
riftlab sim \-\-seconds 30 \-\-out run.csv
.fi
]=])
set(riftlab_man_examples_riftlab [=[
.nf
riftlab                                   # the demo: a DK1 if connected, else the simulated head
riftlab demo \-\-headless \-\-frames 120 \-\-out frames
riftlab sim \-\-seconds 30 \-\-out run.csv && riftlab demo \-\-replay run.csv
riftlab record \-\-seconds 60 \-\-out take.csv   # with a DK1
riftlab info                              # the DK1's hidraw node, whether it opens, what it reports
.fi
]=])
set(riftlab_man_examples_riftlab-demo [=[
.nf
riftlab demo                                       # window(s), or headless frames without a display
riftlab demo \-\-headless \-\-frames 120 \-\-out frames
riftlab demo \-\-source sim:fast_back_and_forth \-\-set prediction.kind=acceleration
riftlab demo \-\-replay run.csv                      # space pauses, F1 hides the UI
riftlab demo \-\-print\-config \-\-print\-format markdown
.fi
]=])
set(riftlab_man_examples_riftlab-render [=[
.nf
riftlab render \-\-headless \-\-pose yaw=30,pitch=\-10,roll=5 \-\-out frame.png
riftlab render \-\-headless \-\-source sim \-\-frames 30 \-\-out frames
.fi
]=])
set(riftlab_man_examples_riftlab-record [=[
.nf
riftlab record \-\-seconds 60 \-\-out take.csv          # progress on stderr; Ctrl\-C stops and keeps the data
riftlab record \-\-seconds 60 \-\-out take.csv \-\-raw    # also take.csv.raw, the raw reports
riftlab record \-\-source emulator \-\-seconds 30 \-\-out emu.csv
riftlab record \-\-seconds 7200 \-\-out long.csv     # two parts: long.001.csv, long.002.csv (\-\-part\-seconds 3600)
riftlab record \-\-source raw:take.csv.raw \-\-seconds 60 \-\-out again.csv
.fi
]=])
set(riftlab_man_examples_riftlab-sim [=[
.nf
riftlab sim \-\-list
riftlab sim \-\-scenario seated \-\-seconds 60 \-\-seed 1 \-\-out seated.csv
riftlab sim \-\-scenario look_around \-\-seconds 30 \-\-gap 10:0.5 \-\-out gap.csv
.fi
]=])
set(riftlab_man_examples_riftlab-info [=[
.nf
riftlab info                      # the hidraw node, whether it opens, and what the DK1 reports
riftlab info \-\-source emulator
riftlab info \-\-hmd\-monitor DUMMY1
.fi
]=])
set(riftlab_man_examples_riftlab-calibrate [=[
.nf
riftlab calibrate                             # turn the DK1 through every direction
riftlab calibrate \-\-log take.csv
riftlab calibrate \-\-source sim \-\-dry\-run
.fi
]=])
set(riftlab_man_examples_riftlab-recover [=[
.nf
riftlab recover take.csv.partial              # writes take.csv
riftlab recover take.csv.partial \-\-out saved.csv
.fi
]=])
set(riftlab_man_examples_riftlab-eval [=[
.nf
riftlab eval orientation run.csv \-\-skip\-start\-s 10
riftlab eval prediction run.csv \-\-horizon\-ms 20,40,60 \-\-out pred
.fi
]=])
set(riftlab_man_examples_riftlab-eval-orientation [=[
.nf
riftlab eval orientation run.csv \-\-skip\-start\-s 10
riftlab eval orientation broad/*.csv.gz \-\-mag on \-\-json
.fi
]=])
set(riftlab_man_examples_riftlab-eval-prediction [=[
.nf
riftlab eval prediction run.csv \-\-horizon\-ms 20,40,60,100 \-\-out pred
riftlab eval prediction run.csv \-\-config ~/.config/riftlab/config.json \-\-out pred\-tuned
.fi
]=])
set(riftlab_man_examples_riftlab-eval-position [=[
.nf
riftlab eval position seated.csv \-\-out pos
.fi
]=])
set(riftlab_man_examples_riftlab-eval-stability [=[
.nf
riftlab eval stability sim:look_around:1 \-\-json \-\-out stab
riftlab eval stability run.csv \-\-csv \-\-out stab
.fi
]=])
set(riftlab_man_examples_riftlab-bench [=[
.nf
riftlab\-bench fusion
riftlab\-bench render
riftlab\-bench device \-\-seconds 10
.fi
]=])
