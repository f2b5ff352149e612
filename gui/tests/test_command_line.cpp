// live-studio's command line without a display: --help, --version and a usage error answer on
// their own, before any QApplication (which would abort with no display to connect to).
#include <QProcess>
#include <QtTest>

class TestCommandLine : public QObject {
  Q_OBJECT

  struct Outcome {
    int exit_code = -1;
    QProcess::ExitStatus status = QProcess::CrashExit;
    QString out, err;
  };

  // Runs live-studio with `arguments` and no display: DISPLAY, WAYLAND_DISPLAY and
  // QT_QPA_PLATFORM removed from its environment.
  static Outcome run(const QStringList& arguments) {
    QProcessEnvironment environment = QProcessEnvironment::systemEnvironment();
    for (const char* name : {"DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"})
      environment.remove(name);
    QProcess process;
    process.setProcessEnvironment(environment);
    process.start(LIVE_STUDIO_PROGRAM, arguments);
    Outcome outcome;
    if (!process.waitForFinished(60000)) {
      process.kill();
      process.waitForFinished();
      return outcome;
    }
    outcome.exit_code = process.exitCode();
    outcome.status = process.exitStatus();
    outcome.out = QString::fromLocal8Bit(process.readAllStandardOutput());
    outcome.err = QString::fromLocal8Bit(process.readAllStandardError());
    return outcome;
  }

 private slots:
  void help_needs_no_display() {
    for (const QString& option : {QString("--help"), QString("-h")}) {
      const Outcome outcome = run({option});
      QCOMPARE(outcome.status, QProcess::NormalExit);
      QVERIFY2(outcome.exit_code == 0, qPrintable(outcome.err));
      QVERIFY2(outcome.out.contains("Usage:"), qPrintable(outcome.out));
      for (const char* listed : {"--plugin-path", "--scene", "--script", "--version", "tasks"})
        QVERIFY2(outcome.out.contains(listed), listed);
    }
  }

  void help_all_lists_qts_options_too() {
    const Outcome outcome = run({"--help-all"});
    QCOMPARE(outcome.status, QProcess::NormalExit);
    QVERIFY2(outcome.exit_code == 0, qPrintable(outcome.err));
    QVERIFY2(outcome.out.contains("--plugin-path"), qPrintable(outcome.out));
    // Qt Core's own options (those of QGuiApplication, such as -platform, need a display).
    QVERIFY2(outcome.out.contains("--qmljsdebugger"), qPrintable(outcome.out));
  }

  void version_needs_no_display() {
    const Outcome outcome = run({"--version"});
    QCOMPARE(outcome.status, QProcess::NormalExit);
    QVERIFY2(outcome.exit_code == 0, qPrintable(outcome.err));
    QVERIFY2(
        QRegularExpression("^live-studio \\d+\\.\\d+\\.\\d+\\n$").match(outcome.out).hasMatch(),
        qPrintable(outcome.out));
  }

  void a_usage_error_exits_with_2_and_says_why() {
    const Outcome unknown = run({"--no-such-option"});
    QCOMPARE(unknown.status, QProcess::NormalExit);
    QCOMPARE(unknown.exit_code, 2);
    QVERIFY2(unknown.err.contains("no-such-option"), qPrintable(unknown.err));
    QVERIFY(unknown.out.isEmpty());
    const Outcome missing = run({"--scene"});
    QCOMPARE(missing.exit_code, 2);
    QVERIFY2(missing.err.contains("scene"), qPrintable(missing.err));
    const Outcome two = run({"a.json", "b.json"});
    QCOMPARE(two.exit_code, 2);
    QVERIFY2(two.err.contains("at most one task file"), qPrintable(two.err));
  }

  // --render's options are checked before anything is loaded or drawn, so without a display:
  // each mistake exits with 2, names the option and what it expected; no PNG is written.
  void a_bad_render_option_exits_with_2_and_says_what_was_expected() {
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString png = dir.filePath("strip.png");
    const struct {
      QStringList arguments;
      const char* said;
    } cases[] = {
        {{"--render", png}, "either --at TIMES"},
        {{"--render", png, "--at", "0", "--frames", "3"}, "either --at TIMES"},
        {{"--render", png, "--at", "0,,2"}, "--at: expected seconds"},
        {{"--render", png, "--at", "-1"}, "found \"-1\""},
        {{"--render", png, "--frames", "0"}, "--frames: expected a number of frames from 1 to 64"},
        {{"--render", png, "--at", "0", "--size", "big"}, "--size: expected a frame's width"},
        {{"--render", png, "--at", "0", "--view", "sideways"}, "--view: expected front-right"},
        {{"--render", png, "--at", "0", "--fps", "0"}, "--fps: expected frames per second"},
        {{"--render", png, "--at", "0", "--order", " "}, "--order: expected an order"},
        {{"--render", dir.filePath("strip.jpg"), "--at", "0"}, "expected a .png file name"},
        {{"--render", png, "--at", "0", "tasks.json"}, "--tasks FILE"},
        {{"--at", "0"}, "--at is an option of --render"},
    };
    for (const auto& [arguments, said] : cases) {
      const Outcome outcome = run(arguments);
      const QString what = arguments.join(' ') + ": " + outcome.err;
      QCOMPARE(outcome.status, QProcess::NormalExit);
      QVERIFY2(outcome.exit_code == 2, qPrintable(what));
      QVERIFY2(outcome.err.contains(said), qPrintable(what));
    }
    QVERIFY(QDir(dir.path()).isEmpty());
  }

  // Valid options but no display: exit 1 with what is needed, not Qt's abort.
  void render_without_a_display_says_to_use_xvfb() {
    QTemporaryDir dir;
    const Outcome outcome = run({"--render", dir.filePath("strip.png"), "--at", "0"});
    QCOMPARE(outcome.status, QProcess::NormalExit);
    QCOMPARE(outcome.exit_code, 1);
    QVERIFY2(outcome.err.contains("xvfb-run -a"), qPrintable(outcome.err));
  }
};

QTEST_GUILESS_MAIN(TestCommandLine)
#include "test_command_line.moc"
