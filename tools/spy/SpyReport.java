// Runs the real lcm-spy viewer (lcm.spy.Spy) for a while, then reports what it
// saw: one line per channel with the type it decoded the channel as, or
// UNDECODABLE, and a screenshot of its window. Used by the headless spy test
// under Xvfb: it checks exactly what a person would read off lcm-spy.
//   java -cp lcm.jar:jchart2d.jar:cdsr_lcmtypes.jar:cdsr_spyreport.jar \
//        SpyReport URL SECONDS SCREENSHOT.png
// Exit codes: 0 every channel decoded, 1 some channel did not, 2 bad usage.
import java.awt.Rectangle;
import java.awt.Robot;
import java.awt.Toolkit;
import java.awt.image.BufferedImage;
import java.io.File;
import java.lang.reflect.Field;
import java.util.ArrayList;
import javax.imageio.ImageIO;

public class SpyReport {
    public static void main(String[] args) throws Exception {
        if (args.length != 3) {
            System.err.println("usage: SpyReport URL SECONDS SCREENSHOT.png");
            System.exit(2);
        }
        lcm.spy.Spy spy = new lcm.spy.Spy(args[0]);
        Thread.sleep((long) (Double.parseDouble(args[1]) * 1000));
        Field f = lcm.spy.Spy.class.getDeclaredField("channelList");
        f.setAccessible(true);
        @SuppressWarnings("unchecked")
        ArrayList<lcm.spy.ChannelData> channels = (ArrayList<lcm.spy.ChannelData>) f.get(spy);
        int bad = 0;
        synchronized (spy) {
            for (lcm.spy.ChannelData cd : channels) {
                // LCM's own start-up probe, sent by every udpm lcm_create: not ours.
                if (cd.name.equals("LCM_SELF_TEST"))
                    continue;
                boolean ok = cd.cls != null && cd.nerrors == 0;
                if (!ok)
                    bad++;
                System.out.printf("%-14s %-24s received %d errors %d%s%n", cd.name,
                                  cd.cls == null ? "?" : cd.cls.getName(), cd.nreceived, cd.nerrors,
                                  ok ? "" : "  UNDECODABLE");
            }
        }
        Rectangle screen = new Rectangle(Toolkit.getDefaultToolkit().getScreenSize());
        BufferedImage shot = new Robot().createScreenCapture(screen);
        ImageIO.write(shot, "png", new File(args[2]));
        System.out.println(channels.size() + " channels (LCM_SELF_TEST not counted), " + bad + " undecodable");
        System.exit(bad == 0 && channels.size() > 0 ? 0 : 1);
    }
}
