# The system keys of package.xml (and dgvmsg's), as rosdistro's rosdep/base.yaml and
# rosdep/python.yaml map them on Debian. Debian's own rosdep (python3-rosdep2) maps the
# ROS packages (/usr/share/python3-rosdep2/debian.yaml); these are the rest, so that
# dev/rosdep_install.sh installs what `rosdep install` does on a machine that can reach
# rosdistro. One difference: rosdistro maps python3-ruamel.yaml on Debian for buster
# and stretch only, so a real `rosdep install` on Debian 12 or 13 stops at it (docs/ros1.md
# says what to do); Debian 12 and 13 have the package, and it is mapped here.
liburdfdom-tools:
  debian: [liburdfdom-tools]
python3-hypothesis:
  debian: [python3-hypothesis]
python3-matplotlib:
  debian: [python3-matplotlib]
python3-numpy:
  debian: [python3-numpy]
python3-pytest:
  debian: [python3-pytest]
python3-rospkg:
  debian: [python3-rospkg]
python3-ruamel.yaml:
  debian: [python3-ruamel.yaml]
python3-scipy:
  debian: [python3-scipy]
python3-serial:
  debian: [python3-serial]
python3-yaml:
  debian: [python3-yaml]
xvfb:
  debian: [xvfb]
