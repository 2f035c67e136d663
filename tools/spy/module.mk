# The headless lcm-spy report used by the spy test.
SPY_REPORT_JAR := build/cdsr_spyreport.jar
$(SPY_REPORT_JAR): tools/spy/SpyReport.java
	@rm -rf build/spyreport && mkdir -p build/spyreport
	javac -nowarn -cp /usr/share/java/lcm.jar -d build/spyreport $<
	jar cf $@ -C build/spyreport .
all: $(SPY_REPORT_JAR)
