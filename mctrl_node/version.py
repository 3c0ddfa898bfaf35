"""The package's version, as package.xml says it (test/test_package.py holds the two
equal): the tools' reports and their JSON say which mctrl-tool made them."""

VERSION = "1.5.0"
