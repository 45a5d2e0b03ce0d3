// A Java agent for spy_test.sh: loaded into lcm-spy's own JVM (started by wbcd-spy, through
// JAVA_TOOL_OPTIONS=-javaagent:spy_probe.jar=OUT;CH1,CH2,...), it reads lcm-spy's channel table
// (the Swing JTable of the main window: Channel, Type, Num Msgs, ..., Undecodable) and writes it
// to OUT, one row per line, tab-separated, so that the test can check what lcm-spy shows without
// OCR. lcm-spy prints nothing per channel on its own.
//
// Sequence: wait until every expected channel has a row with a decoded type (lcm-spy shows
// "?? <fingerprint>" for a type it does not know) or 30 s pass; double-click the first expected
// channel's row, as a user opens the structure viewer, so that lcm-spy decodes every message of
// it (a decode failure counts in Undecodable); wait 2 s; write the table and "probe: done".
import java.awt.Component;
import java.awt.Container;
import java.awt.Frame;
import java.awt.Rectangle;
import java.awt.Window;
import java.awt.event.InputEvent;
import java.awt.event.MouseEvent;
import java.io.FileWriter;
import java.io.PrintWriter;
import java.util.ArrayList;
import java.util.Arrays;
import java.util.List;
import javax.swing.JTable;
import javax.swing.SwingUtilities;
import javax.swing.table.TableModel;

public class SpyProbe {
  public static void premain(String args) {
    final String[] parts = args.split(";", 2);
    final String out = parts[0];
    final List<String> channels =
        Arrays.asList(parts.length > 1 ? parts[1].split(",") : new String[0]);
    Thread t = new Thread(() -> run(out, channels), "wbcd-spy-probe");
    t.setDaemon(true);
    t.start();
  }

  private static JTable findTable(Component c) {
    if (c instanceof JTable) return (JTable) c;
    if (c instanceof Container) {
      for (Component child : ((Container) c).getComponents()) {
        JTable t = findTable(child);
        if (t != null) return t;
      }
    }
    return null;
  }

  private static JTable channelTable() {
    for (Frame f : Frame.getFrames()) {
      JTable t = findTable(f);
      if (t != null && t.getColumnCount() > 1 && "Channel".equals(t.getColumnName(0))) return t;
    }
    return null;
  }

  // The table as lines "Channel\tType\t...", header first; empty when there is no table yet.
  private static List<String> snapshot() {
    final List<String> lines = new ArrayList<>();
    try {
      SwingUtilities.invokeAndWait(() -> {
        JTable t = channelTable();
        if (t == null) return;
        TableModel m = t.getModel();
        StringBuilder h = new StringBuilder();
        for (int c = 0; c < m.getColumnCount(); ++c) {
          h.append(c > 0 ? "\t" : "").append(m.getColumnName(c));
        }
        lines.add(h.toString());
        for (int r = 0; r < m.getRowCount(); ++r) {
          StringBuilder b = new StringBuilder();
          for (int c = 0; c < m.getColumnCount(); ++c) {
            b.append(c > 0 ? "\t" : "").append(String.valueOf(m.getValueAt(r, c)).trim());
          }
          lines.add(b.toString());
        }
      });
    } catch (Exception e) {
      lines.add("probe: error: " + e);
    }
    return lines;
  }

  private static boolean allDecoded(List<String> lines, List<String> channels) {
    for (String ch : channels) {
      boolean ok = false;
      for (String l : lines) {
        String[] f = l.split("\t");
        if (f.length > 1 && f[0].equals(ch) && !f[1].startsWith("??")) ok = true;
      }
      if (!ok) return false;
    }
    return true;
  }

  private static void openViewer(String channel) throws Exception {
    SwingUtilities.invokeAndWait(() -> {
      JTable t = channelTable();
      if (t == null) return;
      for (int r = 0; r < t.getRowCount(); ++r) {
        if (!channel.equals(String.valueOf(t.getValueAt(r, 0)).trim())) continue;
        Rectangle cell = t.getCellRect(r, 0, true);
        int x = cell.x + cell.width / 2, y = cell.y + cell.height / 2;
        long now = System.currentTimeMillis();
        int id[] = {MouseEvent.MOUSE_PRESSED, MouseEvent.MOUSE_RELEASED, MouseEvent.MOUSE_CLICKED};
        for (int i : id) {
          t.dispatchEvent(new MouseEvent(t, i, now, InputEvent.BUTTON1_DOWN_MASK, x, y, 2, false,
                                         MouseEvent.BUTTON1));
        }
        return;
      }
    });
  }

  private static void run(String out, List<String> channels) {
    try (PrintWriter w = new PrintWriter(new FileWriter(out), true)) {
      long deadline = System.currentTimeMillis() + 30000;
      List<String> lines = snapshot();
      while (!allDecoded(lines, channels) && System.currentTimeMillis() < deadline) {
        Thread.sleep(250);
        lines = snapshot();
      }
      if (!channels.isEmpty()) openViewer(channels.get(0));
      Thread.sleep(2000);
      for (String l : snapshot()) w.println(l);
      int windows = 0;
      for (Window win : Window.getWindows()) if (win.isShowing()) ++windows;
      w.println("probe: windows showing: " + windows);
      w.println("probe: done");
    } catch (Exception e) {
      System.err.println("wbcd-spy probe: " + e);
    }
  }
}
