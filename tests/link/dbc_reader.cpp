#include "dbc_reader.h"

#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace st::test {

Dbc parseDbc(const std::string& text, const std::string& origin) {
    static const std::regex bo(R"re(^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)\s+(\w+)\s*$)re");
    static const std::regex sg(
        R"re(^\s+SG_\s+(\w+)\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*\(([-+0-9.eE]+),([-+0-9.eE]+)\)\s*)re"
        R"re(\[([-+0-9.eE]+)\|([-+0-9.eE]+)\]\s*"([^"]*)"\s+[\w,]+\s*$)re");
    static const std::regex fmt(R"re(^BA_\s+"VFrameFormat"\s+BO_\s+(\d+)\s+(\d+)\s*;\s*$)re");
    Dbc dbc;
    DbcMessage* current = nullptr;
    std::istringstream in(text);
    std::string line;
    for (int lineNo = 1; std::getline(in, line); ++lineNo) {
        const std::string where = origin + ":" + std::to_string(lineNo) + ": ";
        std::smatch m;
        if (line.rfind("BO_ ", 0) == 0) {
            if (!std::regex_match(line, m, bo)) throw std::runtime_error(where + "malformed BO_ line");
            DbcMessage msg;
            msg.id = uint32_t(std::stoul(m[1]));
            msg.name = m[2];
            msg.length = unsigned(std::stoul(m[3]));
            msg.sender = m[4];
            if (dbc.messages.count(msg.id)) throw std::runtime_error(where + "duplicate message id");
            current = &(dbc.messages[msg.id] = msg);
        } else if (line.find(" SG_ ") != std::string::npos && line.rfind(" SG_ ", 0) == 0) {
            if (!current) throw std::runtime_error(where + "SG_ outside a BO_");
            if (!std::regex_match(line, m, sg))
                throw std::runtime_error(where + "malformed SG_ line (expected Intel byte order, "
                                                 "no multiplexing): " + line);
            if (m[4] != "1") throw std::runtime_error(where + "Motorola byte order is not used");
            DbcSignal s;
            s.name = m[1];
            s.startBit = unsigned(std::stoul(m[2]));
            s.bitLength = unsigned(std::stoul(m[3]));
            s.isSigned = m[5] == "-";
            s.factor = std::stod(m[6]);
            s.offset = std::stod(m[7]);
            s.minimum = std::stod(m[8]);
            s.maximum = std::stod(m[9]);
            s.unit = m[10];
            if (s.startBit + s.bitLength > current->length * 8)
                throw std::runtime_error(where + "signal " + s.name + " beyond the message length");
            current->signals.push_back(s);
        } else if (line.rfind("BA_ \"VFrameFormat\"", 0) == 0) {
            if (!std::regex_match(line, m, fmt)) throw std::runtime_error(where + "malformed BA_ line");
            const auto it = dbc.messages.find(uint32_t(std::stoul(m[1])));
            if (it == dbc.messages.end()) throw std::runtime_error(where + "BA_ for an unknown message");
            it->second.fd = m[2] == "14" || m[2] == "15";
        } else if (line.empty() || line[0] != ' ') {
            current = nullptr;
        }
    }
    return dbc;
}

Dbc loadDbc(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot open");
    std::stringstream ss;
    ss << in.rdbuf();
    return parseDbc(ss.str(), path);
}

}  // namespace st::test
